#pragma once

#include <Eigen/Core>

namespace ssg::control {

/// A wrench [f; tau]: force [N] then torque [N*m].
using Wrench6 = Eigen::Matrix<double, 6, 1>;
/// A twist [v; omega]: linear velocity [m/s] then angular velocity [rad/s].
using Twist6 = Eigen::Matrix<double, 6, 1>;

}  // namespace ssg::control
