#pragma once

#include <algorithm>
#include <vector>

#include "ssg/arm/robot_model.h"

namespace ssg::control {

/// A joint trajectory sampled at any time, for a position-controlled arm at 1 kHz.
///
/// Between two points: cubic Hermite on positions and velocities when the trajectory
/// gives velocities, linear otherwise; after the last point, the last point is held.
/// Where the trajectory starts:
/// - first point at t = 0: it must lie within `start_tolerance_rad` of `start_q` (the
///   position the arm is commanded to now); the difference is blended out over
///   `blend_s` with a half-cosine, so a trajectory planned from a slightly different
///   measured position starts without a jump;
/// - first point at t > 0: `start_q` at t = 0, at rest, is prepended (the arm is moved
///   there from where it is, as ROS's joint_trajectory_controller does).
class TrajectoryFollower {
 public:
  struct Point {
    double time_s = 0;
    arm::JointVector q_rad = arm::JointVector::Zero();
    arm::JointVector qd_radps = arm::JointVector::Zero();
  };

  struct Limits {
    arm::JointVector lower_rad, upper_rad, velocity_radps;
    double start_tolerance_rad = 0.05;
    /// Relative slack on the velocity limits ("0.05": 5 % above is still accepted).
    double velocity_tolerance = 0.05;
    double blend_s = 0.2;
  };

  struct Sample {
    arm::JointVector q_rad;
    arm::JointVector qd_radps;
    bool done = false;  ///< at or past the last point
  };

  /// Throws std::invalid_argument naming the point and joint for: no points, times not
  /// increasing or negative, non-finite values, a position outside the joint limits, a
  /// velocity (given, or implied by two consecutive points) above the limits, or a
  /// first point at t = 0 too far from `start_q`. `has_velocities` false: the points'
  /// qd are ignored (linear interpolation).
  TrajectoryFollower(std::vector<Point> points, bool has_velocities,
                     const arm::JointVector& start_q, const Limits& limits);

  Sample At(double t_s) const;
  /// [s] when the last point is reached and the start blend is over.
  double duration_s() const { return std::max(points_.back().time_s, blend_s_); }
  size_t size() const { return points_.size(); }
  const Point& back() const { return points_.back(); }

 private:
  std::vector<Point> points_;
  bool hermite_;
  arm::JointVector start_offset_ = arm::JointVector::Zero();
  double blend_s_ = 0;
};

}  // namespace ssg::control
