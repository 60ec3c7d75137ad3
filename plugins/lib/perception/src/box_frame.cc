#include "ssg/perception/box_frame.h"

#include <cmath>

namespace ssg::perception {

double OrientedBox::yaw_rad() const {
  const Eigen::Vector3d x = pose.linear().col(0);
  return std::atan2(x.y(), x.x());
}

OrientedBox MakeBoxFrame(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& sides_m, const Eigen::Vector3d& table_normal,
                         const Eigen::Vector3d& reference_x, double square_threshold_m) {
  // Section 3.3.1: z is the box axis with the highest dot product with the table normal.
  int iz = 0;
  double best = -1;
  for (int k = 0; k < 3; ++k) {
    const double d = std::abs(axes.col(k).normalized().dot(table_normal));
    if (d > best) {
      best = d;
      iz = k;
    }
  }
  Eigen::Vector3d z = axes.col(iz).normalized();
  if (z.dot(table_normal) < 0) z = -z;
  int ia = (iz + 1) % 3, ib = (iz + 2) % 3;
  // x along the shorter side w; with two nearly equal sides the shorter one is noise,
  // so the fixed choice (closest to the reference axis) keeps the frame from flipping.
  int ix;
  if (std::abs(sides_m[ia] - sides_m[ib]) < square_threshold_m) {
    ix = std::abs(axes.col(ia).normalized().dot(reference_x)) >=
                 std::abs(axes.col(ib).normalized().dot(reference_x))
             ? ia
             : ib;
  } else {
    ix = sides_m[ia] < sides_m[ib] ? ia : ib;
  }
  const int iy = ix == ia ? ib : ia;
  Eigen::Vector3d x = axes.col(ix);
  x = (x - x.dot(z) * z).normalized();
  if (x.dot(reference_x) < 0) x = -x;
  const Eigen::Vector3d y = z.cross(x);  // section 3.3.1: Y = Z x X (right-handed)
  OrientedBox box;
  box.pose.linear().col(0) = x;
  box.pose.linear().col(1) = y;
  box.pose.linear().col(2) = z;
  box.pose.translation() = center;
  box.w_m = sides_m[ix];
  box.l_m = sides_m[iy];
  box.h_m = sides_m[iz];
  if (box.w_m > box.l_m) {
    // Only with the fixed choice above: a near-square box whose axis closest to the
    // reference is the longer one by less than the threshold. Its sides are equal to
    // within the noise; reporting them equal keeps w <= l (ssg::msgs::OrientedBox).
    box.w_m = box.l_m = 0.5 * (box.w_m + box.l_m);
  }
  return box;
}

}  // namespace ssg::perception
