#include "ssg/hand/grasp_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssg::hand {

Shape Shape::Sphere(const Eigen::Vector3d& c, double r) {
  Shape s;
  s.kind = Kind::kSphere;
  s.centre_m = c;
  s.radius_m = r;
  return s;
}

Shape Shape::Cylinder(const Eigen::Vector3d& c, double r, double h) {
  Shape s;
  s.kind = Kind::kCylinder;
  s.centre_m = c;
  s.radius_m = r;
  s.height_m = h;
  return s;
}

Shape Shape::Box(const Eigen::Vector3d& c, const Eigen::Vector3d& e) {
  Shape s;
  s.kind = Kind::kBox;
  s.centre_m = c;
  s.extents_m = e;
  return s;
}

double Shape::SignedDistance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - centre_m;
  switch (kind) {
    case Kind::kSphere:
      return q.norm() - radius_m;
    case Kind::kCylinder: {
      const Eigen::Vector2d d(q.head<2>().norm() - radius_m, std::abs(q.z()) - 0.5 * height_m);
      return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
    }
    case Kind::kBox: {
      const Eigen::Vector3d d = q.cwiseAbs() - 0.5 * extents_m;
      return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
    }
  }
  return std::numeric_limits<double>::infinity();
}

Eigen::Vector3d Shape::OutwardNormal(const Eigen::Vector3d& p) const {
  constexpr double h = 1e-6;
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(i) = h;
    g(i) = SignedDistance(p + d) - SignedDistance(p - d);
  }
  const double n = g.norm();
  return n > 0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::UnitZ();
}

double Shape::MinZ() const {
  switch (kind) {
    case Kind::kSphere:
      return centre_m.z() - radius_m;
    case Kind::kCylinder:
      return centre_m.z() - 0.5 * height_m;
    case Kind::kBox:
      return centre_m.z() - 0.5 * extents_m.z();
  }
  return 0.0;
}

Eigen::Vector2d Shape::YRange() const {
  const double half = kind == Kind::kBox ? 0.5 * extents_m.y() : radius_m;
  return {centre_m.y() - half, centre_m.y() + half};
}

namespace {

// [m] spacing of the backbone samples: a fifth of the finger thickness keeps the
// contact depth error well under a millimetre.
constexpr double kSampleSpacing = 0.003;
constexpr int kCoarseSteps = 48;
constexpr int kBisections = 10;

struct Clearance {
  double value;  // [m] min over the backbone of distance - finger half thickness
  Eigen::Vector3d closest;
};

Clearance FingerClearance(const HandModel& model, Side side, double theta, double progress,
                          const Shape& object) {
  const FingerPose pose = model.Finger(side, theta, progress);
  const double half = 0.5 * model.geometry().rigid_height_m;
  Clearance c{std::numeric_limits<double>::infinity(), pose.tip_m};
  for (const auto& q : model.SampleBackbone(pose, kSampleSpacing)) {
    const double d = object.SignedDistance(q) - half;
    if (d < c.value) c = {d, q};
  }
  return c;
}

}  // namespace

FingerContact CloseFingerOn(const HandModel& model, Side side, double theta, const Shape& object) {
  FingerContact fc;
  const Clearance open = FingerClearance(model, side, theta, 0.0, object);
  if (open.value <= 0.0) {
    fc.collides_when_open = true;
    fc.progress = 0.0;
    return fc;
  }
  double lo = 0.0;
  double hi = -1.0;
  for (int k = 1; k <= kCoarseSteps; ++k) {
    const double s = static_cast<double>(k) / kCoarseSteps;
    if (FingerClearance(model, side, theta, s, object).value <= 0.0) {
      hi = s;
      break;
    }
    lo = s;
  }
  if (hi < 0.0) return fc;  // closed in the air
  for (int k = 0; k < kBisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (FingerClearance(model, side, theta, mid, object).value <= 0.0 ? hi : lo) = mid;
  }
  const Clearance at = FingerClearance(model, side, theta, hi, object);
  const Eigen::Vector3d n_out = object.OutwardNormal(at.closest);
  fc.touched = true;
  fc.progress = hi;
  fc.contact.position_m = at.closest - object.SignedDistance(at.closest) * n_out;
  fc.contact.frame = ContactFrame(-n_out);
  return fc;
}

namespace {

std::string AngleText(double a) {
  // The settings of Table 3.2 are multiples of π/36.
  const long k = std::lround(a / (M_PI / 36));
  if (k == 0) return "0";
  long num = k, den = 36;
  for (long g = std::abs(num); g > 1; --g) {
    if (num % g == 0 && den % g == 0) {
      num /= g;
      den /= g;
      break;
    }
  }
  std::string s = (num < 0 ? "-" : "");
  if (std::abs(num) != 1) s += std::to_string(std::abs(num));
  s += "π";
  if (den != 1) s += "/" + std::to_string(den);
  return s;
}

}  // namespace

GraspOnObject CloseOnObject(const HandModel& model, const FingerSetting& setting,
                            const Shape& object) {
  GraspOnObject g;
  g.left = CloseFingerOn(model, Side::kLeft, setting.theta_left_rad, object);
  g.right = CloseFingerOn(model, Side::kRight, setting.theta_right_rad, object);
  if (g.left.touched) g.contacts.push_back(g.left.contact);
  if (g.right.touched) g.contacts.push_back(g.right.contact);
  // The object rests on the scoop: one support contact at the middle of the part of
  // its footprint that lies on the scoop.
  const HandGeometry& geo = model.geometry();
  const Eigen::Vector2d yr = object.YRange();
  const double y0 = std::max(yr(0), 0.0);
  const double y1 = std::min(yr(1), geo.scoop_length_m);
  if (std::abs(object.MinZ()) < 1e-3 && y0 <= y1) {
    Contact scoop;
    const double y = object.kind == Shape::Kind::kSphere ? object.centre_m.y() : 0.5 * (y0 + y1);
    scoop.position_m = Eigen::Vector3d(object.centre_m.x(), y, 0.0);
    scoop.frame = ContactFrame(Eigen::Vector3d::UnitZ());
    g.contacts.push_back(scoop);
  }
  g.feasible = g.left.touched && g.right.touched;
  g.gii = GraspIsotropyIndex(GraspMatrix(g.contacts, object.centre_m, ContactModel::kHardFinger));
  return g;
}

std::vector<GiiRow> ReproduceTable32(const HandModel& model) {
  const double x = model.geometry().mid_plane_x_m;
  // Centred on the scoop where the object fits on it, against the palm otherwise.
  const double mid = 0.5 * model.geometry().scoop_length_m;
  const Shape sphere = Shape::Sphere({x, std::max(mid, 0.035), 0.035}, 0.035);
  const Shape cylinder = Shape::Cylinder({x, std::max(mid, 0.020), 0.080}, 0.020, 0.160);
  const Shape cuboid = Shape::Box({x, std::max(mid, 0.075), 0.065}, {0.030, 0.150, 0.130});
  struct Spec {
    const char* name;
    const Shape* shape;
    FingerSetting s;
    double thesis;
  };
  const double p = M_PI;
  const std::vector<Spec> specs = {
      {"sphere", &sphere, {0, 0}, 0.0304},
      {"sphere", &sphere, {p / 36, -p / 36}, 0.0265},
      {"sphere", &sphere, {p / 18, -p / 18}, 0.0256},
      {"sphere", &sphere, {p / 12, -p / 12}, 0.0147},
      {"cylinder", &cylinder, {p / 2, -p / 2}, 0.0013},
      {"cylinder", &cylinder, {7 * p / 12, -5 * p / 12}, 0.0013},
      {"cylinder", &cylinder, {2 * p / 3, -p / 6}, 0.011},
      {"cylinder", &cylinder, {3 * p / 4, -p / 4}, 0.014},
      {"cuboid", &cuboid, {p / 2, -p / 2}, 0.0106},
      {"cuboid", &cuboid, {7 * p / 12, -5 * p / 12}, 0.0094},
      {"cuboid", &cuboid, {2 * p / 3, -p / 6}, 0.093},
      {"cuboid", &cuboid, {3 * p / 4, -p / 4}, 0.009},
  };
  std::vector<GiiRow> rows;
  for (const auto& sp : specs) {
    const GraspOnObject g = CloseOnObject(model, sp.s, *sp.shape);
    GiiRow r;
    r.object = sp.name;
    r.setting = sp.s;
    r.setting_text = AngleText(sp.s.theta_left_rad) + ", " + AngleText(sp.s.theta_right_rad);
    r.gii = g.gii;
    r.thesis_gii = sp.thesis;
    r.feasible = g.feasible;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace ssg::hand
