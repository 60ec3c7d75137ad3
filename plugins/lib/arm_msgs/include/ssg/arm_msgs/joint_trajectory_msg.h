#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ssg/arm/time_parameterization.h"
#include "ssg/msgs/types.h"

namespace ssg::arm_msgs {

/// An ssg::msgs::JointTrajectory over a time-parameterized arm path (ssg::arm), owning
/// the buffers its sequences borrow: build it, publish msg(), let it go. Shared by the
/// plugins that send trajectories (the planner, the task), so that the message layout
/// (positions, velocities, accelerations per point, names iiwa_joint_1..7) is written
/// in one place.
class JointTrajectoryMsg {
 public:
  JointTrajectoryMsg(const std::vector<arm::TrajectoryPoint>& trajectory,
                     const std::vector<std::string>& joint_names, const std::string& frame_id,
                     int64_t stamp_ns = 0);
  JointTrajectoryMsg(const JointTrajectoryMsg&) = delete;
  JointTrajectoryMsg& operator=(const JointTrajectoryMsg&) = delete;

  /// Valid while this object lives.
  ssg_msgs_JointTrajectory& msg() { return msg_; }

 private:
  std::vector<double> values_;
  std::vector<ssg_msgs_JointTrajectoryPoint> points_;
  std::vector<char*> names_;
  std::string frame_id_;
  ssg_msgs_JointTrajectory msg_{};
};

}  // namespace ssg::arm_msgs
