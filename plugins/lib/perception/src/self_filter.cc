#include "ssg/perception/self_filter.h"

#include <algorithm>

namespace ssg::perception {

bool SelfFilter::Contains(const Eigen::Vector3d& p) const {
  for (const Capsule& c : shapes_.capsules) {
    const Eigen::Vector3d ab = c.b - c.a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double r = c.radius_m + padding_m_;
    if ((c.a + t * ab - p).squaredNorm() <= r * r) return true;
  }
  for (const BoxShape& b : shapes_.boxes) {
    const Eigen::Vector3d q = b.X_base_box.inverse() * p;
    if ((q.cwiseAbs() - b.half_sides_m).maxCoeff() <= padding_m_) return true;
  }
  return false;
}

}  // namespace ssg::perception
