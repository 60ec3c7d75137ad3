#include "mujoco_ray_caster.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "mjcf_builder.h"

namespace ssg::sim::internal {

Eigen::Vector3d GeomNormal(const mjModel* m, const mjData* d, int geom, const Eigen::Vector3d& p,
                           const Eigen::Vector3d& direction) {
  const Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * geom);
  // geom_xmat is row-major: map it transposed.
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * geom);
  const Eigen::Vector3d l = R.transpose() * (p - c);
  const mjtNum* s = m->geom_size + 3 * geom;
  Eigen::Vector3d n;
  switch (m->geom_type[geom]) {
    case mjGEOM_PLANE:
      n = Eigen::Vector3d::UnitZ();
      break;
    case mjGEOM_SPHERE:
      n = l;
      break;
    case mjGEOM_CAPSULE:
      n = l - Eigen::Vector3d(0, 0, std::clamp(l.z(), -s[1], s[1]));
      break;
    case mjGEOM_ELLIPSOID:
      n = Eigen::Vector3d(l.x() / (s[0] * s[0]), l.y() / (s[1] * s[1]), l.z() / (s[2] * s[2]));
      break;
    case mjGEOM_CYLINDER: {
      const double radial = std::hypot(l.x(), l.y());
      if (std::abs(std::abs(l.z()) - s[1]) < std::abs(radial - s[0])) {
        n = Eigen::Vector3d(0, 0, l.z() >= 0 ? 1 : -1);
      } else {
        n = Eigen::Vector3d(l.x(), l.y(), 0);
      }
      break;
    }
    case mjGEOM_BOX: {
      // The face the point is closest to.
      int best = 0;
      double best_gap = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const double gap = std::abs(s[i] - std::abs(l[i]));
        if (gap < best_gap) {
          best_gap = gap;
          best = i;
        }
      }
      n = Eigen::Vector3d::Zero();
      n[best] = l[best] >= 0 ? 1 : -1;
      break;
    }
    default:
      return -direction;
  }
  const double norm = n.norm();
  if (!(norm > 0)) return -direction;
  return R * (n / norm);
}

bool MujocoRayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           double max_distance_m, perception::RayHit* hit) const {
  int geom = -1;
  mjtByte groups[mjNGROUP];
  for (int i = 0; i < mjNGROUP; ++i) groups[i] = i != kCollisionOnlyGroup;
  const mjtNum dist = mj_ray(m_, d_, origin.data(), direction.data(), groups, 1, -1, &geom);
  if (geom < 0 || !(dist > 0) || dist > max_distance_m) return false;
  if (hit) {
    hit->distance_m = dist;
    hit->normal = GeomNormal(m_, d_, geom, origin + dist * direction, direction);
    hit->body = m_->geom_bodyid[geom];
  }
  return true;
}

}  // namespace ssg::sim::internal
