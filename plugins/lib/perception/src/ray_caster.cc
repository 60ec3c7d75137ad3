#include "ssg/perception/ray_caster.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssg::perception {
namespace {

constexpr double kEps = 1e-9;
constexpr double kNoHit = std::numeric_limits<double>::infinity();

// The canonical shapes live in [-1, 1]^3 (unit radius); `t` is the ray parameter, the
// same in canonical and world coordinates because the map between them is affine.
struct CanonicalHit {
  double t = kNoHit;
  Eigen::Vector3d normal;  // canonical, not normalised
};

void Keep(double t, const Eigen::Vector3d& n, CanonicalHit* best) {
  if (t > kEps && t < best->t) {
    best->t = t;
    best->normal = n;
  }
}

void HitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, CanonicalHit* best) {
  double t_near = -kNoHit, t_far = kNoHit;
  int near_axis = 0;
  double near_sign = 1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < kEps) {
      if (std::abs(o[k]) > 1) return;
      continue;
    }
    double t1 = (-1 - o[k]) / d[k], t2 = (1 - o[k]) / d[k];
    double sign = -1;
    if (t1 > t2) {
      std::swap(t1, t2);
      sign = 1;
    }
    if (t1 > t_near) {
      t_near = t1;
      near_axis = k;
      near_sign = sign;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return;
  }
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[near_axis] = near_sign;
  Keep(t_near, n, best);
}

void HitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, CanonicalHit* best) {
  const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1;
  const double disc = b * b - a * c;
  if (disc < 0) return;
  const double t = (-b - std::sqrt(disc)) / a;
  Keep(t, o + t * d, best);
}

// Side of the unit cylinder along `axis`, for |axial coordinate| <= half_length, plus
// flat caps when `caps`.
void HitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int axis, double half_length,
                 bool caps, CanonicalHit* best) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double a = d[i] * d[i] + d[j] * d[j];
  if (a > kEps) {
    const double b = o[i] * d[i] + o[j] * d[j];
    const double c = o[i] * o[i] + o[j] * o[j] - 1;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const Eigen::Vector3d p = o + t * d;
      if (std::abs(p[axis]) <= half_length) {
        Eigen::Vector3d n = p;
        n[axis] = 0;
        Keep(t, n, best);
      }
    }
  }
  if (caps && std::abs(d[axis]) > kEps) {
    for (double s : {-1.0, 1.0}) {
      const double t = (s * half_length - o[axis]) / d[axis];
      const Eigen::Vector3d p = o + t * d;
      if (p[i] * p[i] + p[j] * p[j] <= 1) {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = s;
        Keep(t, n, best);
      }
    }
  }
}

}  // namespace

int AnalyticRayCaster::AddBody(Shape shape, const Eigen::Vector3d& size_m,
                               const Eigen::Isometry3d& X_world_body, int axis) {
  if (shape == Shape::kCompound)
    throw std::invalid_argument("AnalyticRayCaster::AddBody: add a compound's parts one by one");
  Body b;
  b.shape = shape;
  b.X_world_body = X_world_body;
  b.axis = axis;
  b.scale = size_m / 2;
  if (shape == Shape::kCapsule) {
    // The caps are round in the canonical frame; along the axis they take the mean of
    // the two cross-section radii, so a slightly elliptic capsule stays exactly w x l x h.
    const double r_axis = 0.5 * (b.scale[(axis + 1) % 3] + b.scale[(axis + 2) % 3]);
    b.capsule_half_segment = (b.scale[axis] - r_axis) / r_axis;
    b.scale[axis] = r_axis;
  }
  b.R_canonical_world = b.scale.cwiseInverse().asDiagonal() * X_world_body.linear().transpose();
  b.center = X_world_body.translation();
  b.bounding_radius = 0.5 * size_m.norm() + 1e-6;
  bodies_.push_back(b);
  return static_cast<int>(bodies_.size()) - 1;
}

Eigen::Isometry3d PlacedObjectPose(const PlacedObject& placed, const ObjectSpec& spec,
                                   const TableSpec& table) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(placed.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() =
      Eigen::Vector3d(placed.x_m, placed.y_m, table.top_z_m + placed.lift_m + spec.size_m[2] / 2);
  return X;
}

void AnalyticRayCaster::AddScene(const Scene& scene, const ObjectCatalog& catalog) {
  Eigen::Isometry3d X_table = Eigen::Isometry3d::Identity();
  X_table.translation() = Eigen::Vector3d(scene.table.center_xy_m.x(), scene.table.center_xy_m.y(),
                                          scene.table.top_z_m - scene.table.thickness_m / 2);
  AddBody(Shape::kBox,
          Eigen::Vector3d(scene.table.size_xy_m.x(), scene.table.size_xy_m.y(),
                          scene.table.thickness_m),
          X_table);
  for (const PlacedObject& p : scene.objects) {
    const ObjectSpec& spec = catalog.Get(p.object);
    const Eigen::Isometry3d X = PlacedObjectPose(p, spec, scene.table);
    if (spec.shape != Shape::kCompound) {
      AddBody(spec.shape, spec.size_m, X, spec.axis);
      continue;
    }
    for (const ObjectPart& part : spec.parts)
      AddBody(part.shape, part.size_m, X * Eigen::Translation3d(part.center_m), part.axis);
  }
}

bool AnalyticRayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_distance_m, RayHit* hit) const {
  double best_t = max_distance_m;
  bool found = false;
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    const Eigen::Vector3d v = b.center - origin;
    const double tc = v.dot(direction);
    if (tc < -b.bounding_radius || tc - b.bounding_radius > best_t) continue;
    if (v.squaredNorm() - tc * tc > b.bounding_radius * b.bounding_radius) continue;
    const Eigen::Vector3d o = b.R_canonical_world * (origin - b.center);
    const Eigen::Vector3d d = b.R_canonical_world * direction;
    CanonicalHit c;
    switch (b.shape) {
      case Shape::kBox:
        HitBox(o, d, &c);
        break;
      case Shape::kSphere:
      case Shape::kEllipsoid:
        HitSphere(o, d, &c);
        break;
      case Shape::kCylinder:
        HitCylinder(o, d, b.axis, 1.0, true, &c);
        break;
      case Shape::kCapsule: {
        HitCylinder(o, d, b.axis, b.capsule_half_segment, false, &c);
        for (double s : {-1.0, 1.0}) {
          Eigen::Vector3d shift = Eigen::Vector3d::Zero();
          shift[b.axis] = s * b.capsule_half_segment;
          CanonicalHit cap;
          HitSphere(o - shift, d, &cap);
          if (cap.t < c.t) c = cap;
        }
        break;
      }
      case Shape::kCompound:
        break;  // never added
    }
    if (c.t <= best_t) {
      best_t = c.t;
      found = true;
      if (hit) {
        hit->distance_m = c.t;
        hit->normal = (b.X_world_body.linear() * c.normal.cwiseQuotient(b.scale)).normalized();
        hit->body = static_cast<int>(k);
      }
    }
  }
  return found;
}

}  // namespace ssg::perception
