#pragma once

// Conversions between the message types' poses and vectors and Eigen, for plugins
// (header only: including it is what needs Eigen, not ssg::msgs).
#include <Eigen/Geometry>

#include "ssg/msgs/types.h"

namespace ssg::msgs {

inline Eigen::Vector3d ToEigen(const ssg_msgs_Vector3& v) { return {v.x, v.y, v.z}; }

/// As sent, not normalised: the caller decides what a zero or non-unit one means.
inline Eigen::Quaterniond ToEigen(const ssg_msgs_Quaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

inline ssg_msgs_Vector3 ToMsg(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Position and orientation (Hamilton, x y z w) of a rigid transform.
inline ssg_msgs_Pose ToMsg(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d t = X.translation();
  return ssg_msgs_Pose{{t.x(), t.y(), t.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

}  // namespace ssg::msgs
