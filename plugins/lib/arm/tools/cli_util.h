#pragma once

// Helpers shared by ssg-fk, ssg-ik and ssg-plan (header-only: one TU per tool).

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ssg/arm/arm_error.h"

namespace ssg::arm::cli {

/// "a,b,c" -> numbers; throws ArmError naming the option when a value is not a finite
/// number or the count is not `count` (0: any).
inline std::vector<double> ParseNumbers(const std::string& text, size_t count,
                                        const std::string& option, const std::string& form) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      throw ArmError(option + ": '" + item + "' is not a finite number (expected " + form + ")");
    out.push_back(v);
  }
  if (count != 0 && out.size() != count)
    throw ArmError(option + ": expected " + std::to_string(count) + " values (" + form + "), got " +
                   std::to_string(out.size()));
  return out;
}

inline nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

template <typename V>
nlohmann::json VectorJson(const V& v) {
  std::vector<double> out(v.data(), v.data() + v.size());
  return out;
}

inline std::string PoseText(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  std::ostringstream os;
  os.precision(5);
  os << std::fixed << "xyz [" << X.translation().x() << ", " << X.translation().y() << ", "
     << X.translation().z() << "] m, quaternion xyzw [" << q.x() << ", " << q.y() << ", " << q.z()
     << ", " << q.w() << "]";
  return os.str();
}

template <typename V>
std::string VectorText(const V& v) {
  std::ostringstream os;
  os.precision(4);
  os << std::fixed << "[";
  for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

}  // namespace ssg::arm::cli
