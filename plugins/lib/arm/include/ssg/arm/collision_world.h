#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"

namespace ssg::arm {

/// A box of the environment (table, camera stand, object) in {base}.
struct EnvironmentBox {
  std::string name;
  Eigen::Isometry3d X_base_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< side lengths along box x, y, z
};

struct CollisionOptions {
  /// Skip a shape pair whose bounding spheres do not overlap before calling FCL's
  /// narrow phase. Off = every pair goes to FCL (the baseline of the benchmark).
  bool bounding_sphere_culling = true;
  /// [m] grows every robot shape (radii and half sides) by this much. The default covers
  /// the planner's discrete motion checks: no point of the arm moves more than ~1.7 cm
  /// per 0.01 rad of joint-space distance (Σ lever arms² ≈ 1.73² m²), so with checks
  /// every 0.01 rad a 1 cm padding keeps the real, unpadded arm free in between.
  double robot_padding_m = 0.01;
  /// [m] padding of the finger shapes (SetFingerShapes). Not robot_padding_m: at the
  /// pre-grasp the open C2 fingers pass 6 mm beside a 5 cm bottle, which the 5 mm target
  /// margin of the scene already takes.
  double finger_padding_m = 0.0;
  bool self_collision = true;
  /// Shape pairs (by shape name) never checked against each other. The default: link 5
  /// against link 7, the F/T sensor and the adapter. The real iiwa bends joint 6 to
  /// ±120° without these touching (its wrist housings nest); the capsules cannot nest,
  /// and would forbid wrist bends beyond ~100°. The gripper against link 5 is checked.
  std::vector<std::pair<std::string, std::string>> disabled_pairs{
      {"iiwa_link_5", "iiwa_link_7"}, {"iiwa_link_5", "ft_sensor"}, {"iiwa_link_5", "ssg_adapter"}};
};

/// The robot (capsules and cylinders from the URDF, the gripper's shapes on body 7, a
/// carried object) against the environment boxes and itself, with FCL's narrow phase.
/// Self-collision checks bodies at least two apart in the chain (adjacent ones touch at
/// their joint by construction), each shape padded by half robot_padding_m (the pair's
/// relative motion is covered by the sum). The base is not checked against the environment: it
/// is bolted to the table and cannot move out of anything. Not thread-safe.
class CollisionWorld {
 public:
  CollisionWorld(const RobotModel& model, const CollisionOptions& options = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Replaces the environment. Throws ArmError for a non-finite or non-positive box.
  void SetEnvironment(const std::vector<EnvironmentBox>& boxes);
  /// Puts these shapes, given in {H}, on the hand in place of any set before (the open
  /// fingers of the configuration being planned, OpenFingerShapes; {} = none). They are
  /// padded by CollisionOptions::finger_padding_m only.
  void SetFingerShapes(const std::vector<Shape>& shapes_in_hand);
  /// Attaches a box given in {H} to the hand (the grasped object), replacing any other.
  void AttachToHand(const EnvironmentBox& box_in_hand);
  void DetachFromHand();

  bool IsCollisionFree(const JointVector& q) const;
  /// "" if q is collision-free, else the first colliding pair: "iiwa_link_4 vs table".
  std::string DescribeCollision(const JointVector& q) const;

  /// IsCollisionFree calls since construction or ResetCounters.
  uint64_t checks() const;
  /// FCL narrow-phase calls since construction or ResetCounters.
  uint64_t narrow_phase_calls() const;
  void ResetCounters();
  const RobotModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssg::arm
