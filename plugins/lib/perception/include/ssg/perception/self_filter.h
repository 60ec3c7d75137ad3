#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace ssg::perception {

/// A capsule: the points within radius_m of the segment a-b [m, base frame].
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

/// A box posed in the base frame with half sides [m] along its own axes.
struct BoxShape {
  Eigen::Isometry3d X_base_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_sides_m = Eigen::Vector3d::Zero();
};

/// The robot's geometry at one instant, in the base frame: what the arm's kinematic
/// model produces from a joint state (links as capsules, the gripper as boxes).
struct RobotShapes {
  std::vector<Capsule> capsules;
  std::vector<BoxShape> boxes;
  bool empty() const { return capsules.empty() && boxes.empty(); }
};

/// Removes the points that belong to the robot, so the end-effector near the table is
/// never taken for an object (the thesis used the Realtime URDF Filter, section 3.3.1).
/// Instead of rendering the URDF it tests each point against the robot's primitive
/// shapes inflated by a padding that absorbs calibration error and depth noise.
class SelfFilter {
 public:
  explicit SelfFilter(double padding_m = 0.01) : padding_m_(padding_m) {}

  void set_shapes(RobotShapes shapes) { shapes_ = std::move(shapes); }
  const RobotShapes& shapes() const { return shapes_; }
  double padding_m() const { return padding_m_; }

  /// Whether the point p_base [m] lies inside a padded robot shape.
  bool Contains(const Eigen::Vector3d& p_base) const;

 private:
  RobotShapes shapes_;
  double padding_m_;
};

}  // namespace ssg::perception
