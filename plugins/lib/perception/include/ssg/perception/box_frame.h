#pragma once

#include <Eigen/Geometry>

namespace ssg::perception {

/// An oriented box: pose of its frame and its sides along that frame's x, y, z.
struct OrientedBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< box centre and axes
  double w_m = 0.0;  ///< [m] side along the box x (the shorter side on the table)
  double l_m = 0.0;  ///< [m] side along the box y (the longer side on the table)
  double h_m = 0.0;  ///< [m] side along the box z (normal to the table)
  /// [rad] rotation of the box x axis about the frame's z, in (-pi/2, pi/2].
  double yaw_rad() const;
};

/// The box frame rule of thesis section 3.3.1 (and 4.1). Given the box centre, its
/// three edge directions `axes` (columns, any order and sign) and the side lengths along
/// them, builds the frame: z = the axis with the largest |dot| with `table_normal`
/// (signed to point along it), x along the shorter of the two other sides (w), y along
/// the longer (l), y = z x x. When the two in-plane sides differ by less than
/// `square_threshold_m` the choice between them is fixed instead: x is the in-plane axis
/// closest to `reference_x` (the base x), so the frame does not flip between frames;
/// if that makes the side along x the longer one, both sides are reported as their
/// mean (equal within the threshold), so that w <= l always holds.
/// x is signed to have a non-negative dot with reference_x.
OrientedBox MakeBoxFrame(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& sides_m, const Eigen::Vector3d& table_normal,
                         const Eigen::Vector3d& reference_x, double square_threshold_m);

}  // namespace ssg::perception
