#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "ssg/perception/object_catalog.h"

namespace ssg::perception {

/// Where a ray hit a surface.
struct RayHit {
  double distance_m = 0.0;                            ///< [m] along the unit ray direction
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal at the hit
  int body = -1;                                      ///< index of the body hit, caster-specific
};

/// What a depth camera casts its rays against. The analytic caster below serves the
/// tests and the stand-alone sensor; the simulator implements this interface on its
/// physics scene, so the same camera model renders what the simulator simulates.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  /// The first hit of the ray origin + t * direction, 0 < t <= max_distance_m, in the
  /// world frame; `direction` is a unit vector. Returns false when nothing is hit.
  /// Must be safe to call concurrently.
  virtual bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    double max_distance_m, RayHit* hit) const = 0;
};

/// Closed-form ray casting against boxes, cylinders, spheres, capsules and ellipsoids.
/// Every body is a canonical unit shape scaled per axis and placed by a rigid pose, so
/// elliptic cross-sections (a banana is 3.5 x 3.3 cm) need no special code.
class AnalyticRayCaster final : public RayCaster {
 public:
  /// Adds a body filling the box `size_m` (x, y, z extents in its own frame) posed at
  /// X_world_body. `axis` (0, 1, 2) is the local axis of a cylinder or capsule.
  /// Returns the body index reported in RayHit::body.
  int AddBody(Shape shape, const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_world_body,
              int axis = 2);

  /// Adds the table (body 0) and every object of `scene`, in order: one body per
  /// object, or per part of a compound.
  void AddScene(const Scene& scene, const ObjectCatalog& catalog);

  bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_distance_m,
            RayHit* hit) const override;

  size_t num_bodies() const { return bodies_.size(); }

 private:
  struct Body {
    Shape shape;
    Eigen::Isometry3d X_world_body;
    Eigen::Matrix3d R_canonical_world;  // rotate into the body, then scale to canonical
    Eigen::Vector3d scale;              // canonical -> body, per axis
    double capsule_half_segment = 0.0;  // canonical half-length of the capsule's cylinder
    Eigen::Vector3d center;
    double bounding_radius;
    int axis;
  };
  std::vector<Body> bodies_;
};

/// The pose of a placed object's box in the base frame (box centre, yaw about +z).
Eigen::Isometry3d PlacedObjectPose(const PlacedObject& placed, const ObjectSpec& spec,
                                   const TableSpec& table);

}  // namespace ssg::perception
