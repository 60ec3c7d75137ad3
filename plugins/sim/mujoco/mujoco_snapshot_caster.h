#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ssg/perception/ray_caster.h"

struct mjModel_;
struct mjData_;

namespace ssg::sim {

/// Which geoms a snapshot leaves out, and how it stands in for the shapes the analytic
/// caster has no closed form of.
struct SnapshotOptions {
  /// Geom groups left out, bit g for group g. Default: group 3, the world's
  /// collision-only geoms (the table's top plane, `kCollisionOnlyGroup` in
  /// plugins/lib/sim/src/mjcf_builder.h), which World::caster() leaves out too.
  uint32_t excluded_groups = 1u << 3;
  /// [m] side of the box that stands in for an unbounded plane (MuJoCo size 0).
  double infinite_plane_side_m = 100.0;
  /// [m] thickness of the box that stands in for a plane, below its surface.
  double plane_thickness_m = 0.01;
};

/// perception::RayCaster over a snapshot of a MuJoCo scene: every geom that mj_ray
/// would see (not invisible: rgba or material alpha 0; not in an excluded group) as a
/// closed-form shape of perception::AnalyticRayCaster, at its pose when Update() ran.
/// RayHit::body is the MuJoCo body id of the geom hit, as with World::caster().
///
/// Exact for boxes, spheres, capsules, cylinders and ellipsoids. A plane becomes a thin
/// box under its surface (a finite plane its own size; an unbounded one
/// infinite_plane_side_m): seen from above it is the same surface, seen from below it
/// is hit where mj_ray, single-sided, lets the ray through. A mesh becomes the bounding
/// box of its vertices in the geom frame (a mesh with concavities or a non-box outline
/// reads closer than it is). Height fields are left out (counted in num_skipped()). The
/// cell built by ssg::sim has only primitives and one collision-only plane.
///
/// Speed: geoms are culled by bounding spheres, per MuJoCo body, then per geom. Given a
/// viewpoint, Update() also sorts the bodies into bins of ray direction as seen from
/// it (a cube map), so that a ray cast from exactly that point (a fixed camera's
/// origin) tests only the few bodies whose bounding spheres its bin can see; rays from
/// elsewhere test every body. A 512 x 424 frame of the cell then costs ~30 ms on one
/// core, 3.5-4.5x less than mj_ray per pixel and ~1.3x the stand-alone sensor's table
/// and objects (bench/sim/README.md). Cast() is const and safe to call concurrently;
/// Update() is not.
class MujocoSnapshotCaster final : public perception::RayCaster {
 public:
  explicit MujocoSnapshotCaster(const SnapshotOptions& options = {});

  /// Takes the current geom poses of `data` (geom_xpos, geom_xmat: what the last
  /// mj_kinematics, mj_forward or mj_step1 computed) and the shapes of `model`.
  void Update(const mjModel_* model, const mjData_* data);
  /// The same, with the direction bins of rays cast from `viewpoint` [m, world frame].
  void Update(const mjModel_* model, const mjData_* data, const Eigen::Vector3d& viewpoint);

  bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_distance_m,
            perception::RayHit* hit) const override;

  /// Shapes in the snapshot.
  size_t num_shapes() const { return num_shapes_; }
  /// Visible geoms of a type without a stand-in (height fields).
  size_t num_skipped() const { return num_skipped_; }

 private:
  // The geoms of one MuJoCo body, culled as one before their own bounding spheres.
  struct Group {
    perception::AnalyticRayCaster shapes;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = 0.0;
    int body = -1;
  };
  // Cube map of ray directions: face (axis, sign) x kBins x kBins.
  static constexpr int kBins = 32;
  static int BinOf(const Eigen::Vector3d& direction);
  void BinGroups(const Eigen::Vector3d& viewpoint);

  SnapshotOptions options_;
  std::vector<Group> groups_;
  // Per bin: its centre direction, cos and sin of the angle to its farthest corner.
  std::vector<Eigen::Vector3d> bin_center_;
  std::vector<double> bin_cos_, bin_sin_;
  // The groups each bin can see from viewpoint_ (bin b: bin_groups_[bin_start_[b] ..
  // bin_start_[b + 1]), ascending), when binned_.
  bool binned_ = false;
  Eigen::Vector3d viewpoint_ = Eigen::Vector3d::Zero();
  std::vector<int> bin_start_, bin_groups_;
  size_t num_shapes_ = 0;
  size_t num_skipped_ = 0;
};

}  // namespace ssg::sim
