#pragma once

#include "ssg/perception/ray_caster.h"

struct mjModel_;
struct mjData_;

namespace ssg::sim::internal {

/// perception::RayCaster over a MuJoCo scene: mj_ray against every geom, with the exact
/// outward normal of the primitive hit. Reads the model and the data's geom poses only,
/// so concurrent casts are safe while nobody steps the data. RayHit::body is the MuJoCo
/// body id of the geom hit.
class MujocoRayCaster final : public perception::RayCaster {
 public:
  MujocoRayCaster(const mjModel_* model, const mjData_* data) : m_(model), d_(data) {}

  bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_distance_m,
            perception::RayHit* hit) const override;

 private:
  const mjModel_* m_;
  const mjData_* d_;
};

/// Outward unit normal, in the world frame, of geom `geom` at the world point `p` on (or
/// near) its surface: plane, sphere, capsule, ellipsoid, cylinder, box; other types get
/// -direction.
Eigen::Vector3d GeomNormal(const mjModel_* m, const mjData_* d, int geom, const Eigen::Vector3d& p,
                           const Eigen::Vector3d& direction);

}  // namespace ssg::sim::internal
