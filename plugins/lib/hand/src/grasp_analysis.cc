#include "ssg/hand/grasp_analysis.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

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

// [m] penalty length of the contact model: a rigid phalanx pressed 1 mm into the object
// costs as much energy as a module held 2 rad off its free bend, so the rest pose
// penetrates well under a millimetre (the TPU and rubber of a real contact).
constexpr double kPenetrationScale = 0.0005;
// [m] a phalanx within this of the surface at rest presses on it.
constexpr double kContactTolerance = 0.0002;
// Tension steps from the first contact to the stall (WrapFingerOn).
constexpr int kTensionSteps = 12;
// Samples along each rigid phalanx (23 mm: one every ~3 mm).
constexpr int kPhalanxSamples = 8;

// Samples along the backbone of rigid phalanx k (nodes 2k .. 2k+1).
void PhalanxSamples(const FingerPose& pose, int k, std::vector<Eigen::Vector3d>* out) {
  const Eigen::Vector3d& a = pose.nodes_m[2 * k];
  const Eigen::Vector3d& b = pose.nodes_m[2 * k + 1];
  for (int s = 0; s <= kPhalanxSamples; ++s) {
    out->push_back(a + (b - a) * (static_cast<double>(s) / kPhalanxSamples));
  }
}

// Elastic energy of the modules and the penalty of entering the object or the plane
// z = 0 (scoop and table), as Ceres residuals.
class WrapCost : public ceres::CostFunction {
 public:
  WrapCost(const HandModel& model, Side side, double theta, const Shape& object,
           double free_bend)
      : model_(model), side_(side), theta_(theta), object_(object), free_bend_(free_bend) {
    const int m = model.geometry().rigid_modules;
    mutable_parameter_block_sizes()->push_back(m - 1);
    set_num_residuals((m - 1) + 2 * (m - 1) * (kPhalanxSamples + 1));
  }

  bool Evaluate(double const* const* x, double* r, double** jacobians) const override {
    const int nb = model_.geometry().rigid_modules - 1;
    Eval(x[0], r);
    if (jacobians && jacobians[0]) {
      // Central differences: the squared penalties are C¹ where they switch on, and the
      // three bends are too few to be worth automatic differentiation of the kinematics.
      constexpr double h = 1e-7;
      std::vector<double> xp(x[0], x[0] + nb), rp(num_residuals()), rm(num_residuals());
      for (int j = 0; j < nb; ++j) {
        const double x0 = xp[j];
        xp[j] = x0 + h;
        Eval(xp.data(), rp.data());
        xp[j] = x0 - h;
        Eval(xp.data(), rm.data());
        xp[j] = x0;
        for (int i = 0; i < num_residuals(); ++i) {
          jacobians[0][i * nb + j] = (rp[i] - rm[i]) / (2 * h);
        }
      }
    }
    return true;
  }

 private:
  void Eval(const double* b, double* r) const {
    const HandGeometry& g = model_.geometry();
    const int nb = g.rigid_modules - 1;
    std::vector<double> bends(b, b + nb);
    for (int j = 0; j < nb; ++j) r[j] = bends[j] - free_bend_;
    const FingerPose pose = model_.FingerWithBends(side_, theta_, bends);
    const double half = 0.5 * g.rigid_height_m;
    std::vector<Eigen::Vector3d> q;
    // Only the moving rigid phalanxes are checked: they carry the contacts, and the thin
    // flexible modules between them (2.5 mm) end on their ends.
    for (int k = 1; k <= nb; ++k) PhalanxSamples(pose, k, &q);
    int i = nb;
    for (const auto& p : q) {
      r[i++] = std::max(0.0, half - object_.SignedDistance(p)) / kPenetrationScale;
      r[i++] = std::max(0.0, half - p.z()) / kPenetrationScale;
    }
  }

  const HandModel& model_;
  Side side_;
  double theta_;
  const Shape& object_;
  double free_bend_;  // [rad] where the tension would bend each module in free space
};

}  // namespace

FingerWrap WrapFingerOn(const HandModel& model, Side side, double theta, const Shape& object) {
  FingerWrap w;
  const HandGeometry& g = model.geometry();
  const int nb = g.rigid_modules - 1;
  // Start where the free closing motion first meets the object: a pose outside it.
  const FingerContact first = CloseFingerOn(model, side, theta, object);
  if (first.collides_when_open) {
    w.collides_when_open = true;
    return w;
  }
  w.bends_rad.assign(nb, first.progress * g.flex_max_bend_rad);
  if (first.touched) {
    // Quasi-static: the tension rises in steps from the first contact to the stall,
    // each rest pose starting from the previous one, so that no step is large enough
    // for a phalanx to jump through the object (the penalty only sees penetration).
    const double b0 = first.progress * g.flex_max_bend_rad;
    for (int step = 1; step <= kTensionSteps; ++step) {
      const double free_bend = b0 + (g.flex_max_bend_rad - b0) * step / kTensionSteps;
      ceres::Problem problem;
      problem.AddResidualBlock(new WrapCost(model, side, theta, object, free_bend), nullptr,
                               w.bends_rad.data());
      for (int j = 0; j < nb; ++j) {
        // The modules can be bent back by the object as far as forward (elastic TPU).
        problem.SetParameterLowerBound(w.bends_rad.data(), j, -g.flex_max_bend_rad);
        problem.SetParameterUpperBound(w.bends_rad.data(), j, g.flex_max_bend_rad);
      }
      ceres::Solver::Options o;
      o.max_num_iterations = 100;
      o.function_tolerance = 1e-12;
      o.gradient_tolerance = 1e-12;
      o.parameter_tolerance = 1e-10;
      // Small trust regions: the rest pose moves continuously with the tension.
      o.initial_trust_region_radius = 1e-2;
      o.max_trust_region_radius = 1e-1;
      ceres::Solver::Summary summary;
      ceres::Solve(o, &problem, &summary);
    }
  }
  const FingerPose pose = model.FingerWithBends(side, theta, w.bends_rad);
  const double half = 0.5 * g.rigid_height_m;
  for (int k = 0; k <= nb; ++k) {
    std::vector<Eigen::Vector3d> q;
    PhalanxSamples(pose, k, &q);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d at = q.front();
    for (const auto& p : q) {
      const double d = object.SignedDistance(p) - half;
      if (d < best) best = d, at = p;
    }
    if (best > kContactTolerance) continue;
    const Eigen::Vector3d n_out = object.OutwardNormal(at);
    Contact c;
    c.position_m = at - object.SignedDistance(at) * n_out;
    c.frame = ContactFrame(-n_out);
    w.contacts.push_back(c);
    w.phalanges.push_back(k);
  }
  w.touched = !w.contacts.empty();
  return w;
}

namespace {

// Point contacts at the vertices of the object's patches on the scoop (z = 0) and on
// the palm (y = 0), where the object rests on them.
void SupportContacts(const HandGeometry& geo, const Shape& object, const ContactOptions& opt,
                     std::vector<Contact>* out) {
  constexpr double kTouch = 1e-3;
  const Eigen::Vector3d c = object.centre_m;
  const double sx0 = geo.mid_plane_x_m - 0.5 * geo.scoop_width_m;
  const double sx1 = geo.mid_plane_x_m + 0.5 * geo.scoop_width_m;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n_in) {
    Contact k;
    k.position_m = p;
    k.frame = ContactFrame(n_in);
    out->push_back(k);
  };
  if (opt.scoop_contacts && std::abs(object.MinZ()) < kTouch) {
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    auto on_scoop = [&](double x, double y) {
      return x >= sx0 && x <= sx1 && y >= -1e-9 && y <= geo.scoop_length_m + 1e-9;
    };
    if (object.kind == Shape::Kind::kSphere) {
      if (on_scoop(c.x(), c.y())) add({c.x(), c.y(), 0.0}, up);
    } else if (object.kind == Shape::Kind::kCylinder) {
      // The rim of the base disc, where the scoop carries it (4 points).
      for (int k = 0; k < 4; ++k) {
        const double a = k * M_PI / 2;
        const double x = c.x() + object.radius_m * std::cos(a);
        const double y = c.y() + object.radius_m * std::sin(a);
        if (on_scoop(x, y)) add({x, y, 0.0}, up);
      }
    } else {
      const double x0 = std::max(c.x() - 0.5 * object.extents_m.x(), sx0);
      const double x1 = std::min(c.x() + 0.5 * object.extents_m.x(), sx1);
      const double y0 = std::max(c.y() - 0.5 * object.extents_m.y(), 0.0);
      const double y1 = std::min(c.y() + 0.5 * object.extents_m.y(), geo.scoop_length_m);
      if (x0 < x1 && y0 < y1) {
        for (double x : {x0, x1})
          for (double y : {y0, y1}) add({x, y, 0.0}, up);
      }
    }
  }
  if (opt.palm_contacts && std::abs(object.YRange()(0)) < kTouch) {
    const Eigen::Vector3d out_of_palm = Eigen::Vector3d::UnitY();
    const double z0 = std::max(object.MinZ(), 0.0);
    if (object.kind == Shape::Kind::kSphere) {
      add({c.x(), 0.0, c.z()}, out_of_palm);
    } else {
      const double top = object.kind == Shape::Kind::kBox ? c.z() + 0.5 * object.extents_m.z()
                                                           : c.z() + 0.5 * object.height_m;
      const double z1 = std::min(top, geo.wrist_height_m);
      if (object.kind == Shape::Kind::kCylinder) {
        // A line contact along the cylinder's side: its two ends.
        for (double z : {z0, z1}) add({c.x(), 0.0, z}, out_of_palm);
      } else {
        for (double x : {c.x() - 0.5 * object.extents_m.x(), c.x() + 0.5 * object.extents_m.x()})
          for (double z : {z0, z1}) add({x, 0.0, z}, out_of_palm);
      }
    }
  }
}

}  // namespace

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
                            const Shape& object, const ContactOptions& options) {
  GraspOnObject g;
  g.left = CloseFingerOn(model, Side::kLeft, setting.theta_left_rad, object);
  g.right = CloseFingerOn(model, Side::kRight, setting.theta_right_rad, object);
  if (options.wrap_fingers) {
    for (const auto& [side, theta, fc] :
         {std::tuple{Side::kLeft, setting.theta_left_rad, &g.left},
          std::tuple{Side::kRight, setting.theta_right_rad, &g.right}}) {
      const FingerWrap w = WrapFingerOn(model, side, theta, object);
      fc->touched = w.touched;
      if (w.touched) fc->contact = w.contacts.front();
      g.contacts.insert(g.contacts.end(), w.contacts.begin(), w.contacts.end());
      (side == Side::kLeft ? g.left_contacts : g.right_contacts) =
          static_cast<int>(w.contacts.size());
    }
  } else {
    if (g.left.touched) g.contacts.push_back(g.left.contact);
    if (g.right.touched) g.contacts.push_back(g.right.contact);
    g.left_contacts = g.left.touched;
    g.right_contacts = g.right.touched;
  }
  const size_t fingers = g.contacts.size();
  SupportContacts(model.geometry(), object, options, &g.contacts);
  g.support_contacts = static_cast<int>(g.contacts.size() - fingers);
  g.feasible = g.left.touched && g.right.touched;
  // The moment rows scale with the length unit; so does the GII (docs/hand.md).
  std::vector<Contact> scaled = g.contacts;
  for (auto& c : scaled) c.position_m /= options.length_unit_m;
  g.gii = GraspIsotropyIndex(
      GraspMatrix(scaled, object.centre_m / options.length_unit_m, options.contact_model));
  return g;
}

std::vector<GiiRow> ReproduceTable32(const HandModel& model, const ContactOptions& options) {
  const double x = model.geometry().mid_plane_x_m;
  // Each object stands on the scoop, centred between the fingers: centred on the scoop
  // where it fits on it (the CM on the scoop, section 3.3.3), against the palm where it
  // is longer than the scoop. One rule for the three objects.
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
    const GraspOnObject g = CloseOnObject(model, sp.s, *sp.shape, options);
    GiiRow r;
    r.object = sp.name;
    r.setting = sp.s;
    r.setting_text = AngleText(sp.s.theta_left_rad) + ", " + AngleText(sp.s.theta_right_rad);
    r.gii = g.gii;
    r.thesis_gii = sp.thesis;
    r.feasible = g.feasible;
    r.left_contacts = g.left_contacts;
    r.right_contacts = g.right_contacts;
    r.support_contacts = g.support_contacts;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace ssg::hand
