#include "ssg/arm_msgs/joint_trajectory_msg.h"

#include <cmath>

#include "ssg/framework/dds.h"

namespace ssg::arm_msgs {

JointTrajectoryMsg::JointTrajectoryMsg(const std::vector<arm::TrajectoryPoint>& traj,
                                       const std::vector<std::string>& joint_names,
                                       const std::string& frame_id, int64_t stamp_ns)
    : values_(traj.size() * 3 * arm::kNumJoints), points_(traj.size()), frame_id_(frame_id) {
  constexpr int n = arm::kNumJoints;
  for (size_t k = 0; k < traj.size(); ++k) {
    double* q = &values_[k * 3 * n];
    for (int i = 0; i < n; ++i) {
      q[i] = traj[k].q[i];
      q[n + i] = traj[k].qd[i];
      q[2 * n + i] = traj[k].qdd[i];
    }
    points_[k].time_from_start_ns = static_cast<int64_t>(std::llround(traj[k].time_s * 1e9));
    dds::Borrow(points_[k].position_rad, q, n);
    dds::Borrow(points_[k].velocity_radps, q + n, n);
    dds::Borrow(points_[k].acceleration_radps2, q + 2 * n, n);
  }
  for (const auto& name : joint_names) names_.push_back(const_cast<char*>(name.c_str()));
  dds::Borrow(msg_.header.frame_id, frame_id_);
  msg_.header.stamp_ns = stamp_ns;
  dds::Borrow(msg_.joint_names, names_);
  dds::Borrow(msg_.points, points_);
}

}  // namespace ssg::arm_msgs
