#pragma once

// A URDF pose as an Eigen transform, for the code that reads the robot description
// itself (the arm model, the controller's sensor tool). Needs urdfdom's headers.
#include <urdf_model/pose.h>

#include <Eigen/Geometry>

namespace ssg::arm {

/// X_parent_child of a URDF <origin> (its quaternion normalised).
inline Eigen::Isometry3d UrdfPoseToIsometry(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

}  // namespace ssg::arm
