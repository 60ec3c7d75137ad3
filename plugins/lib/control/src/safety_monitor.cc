#include "ssg/control/safety_monitor.h"

#include <stdexcept>
#include <string>

namespace ssg::control {

const char* ToString(AbortReason reason) {
  switch (reason) {
    case AbortReason::kNone:
      return "none";
    case AbortReason::kForceLimit:
      return "force_limit";
    case AbortReason::kWrenchTimeout:
      return "wrench_timeout";
    case AbortReason::kJointStateTimeout:
      return "joint_state_timeout";
    case AbortReason::kJointLimit:
      return "joint_limit";
  }
  return "unknown";
}

SafetyMonitor::SafetyMonitor(const Params& params) : params_(params) {
  if (!(params.force_limit_n > 0) || !(params.wrench_timeout_s > 0) ||
      !(params.joint_state_timeout_s > 0)) {
    throw std::invalid_argument(
        "SafetyMonitor: force_limit_n, wrench_timeout_s and joint_state_timeout_s must be > 0");
  }
  if (params.q_min_rad.size() != params.q_max_rad.size()) {
    throw std::invalid_argument("SafetyMonitor: q_min_rad and q_max_rad differ in size");
  }
}

void SafetyMonitor::Reset() {
  wrench_age_s_ = joint_state_age_s_ = 0.0;
  reason_ = AbortReason::kNone;
  breached_joint_ = -1;
}

AbortReason SafetyMonitor::Step(double dt_s, const Eigen::Vector3d& f_ext_n,
                                const Eigen::VectorXd& q_rad) {
  wrench_age_s_ += dt_s;
  joint_state_age_s_ += dt_s;
  if (tripped()) return reason_;
  if (wrench_age_s_ > params_.wrench_timeout_s) {
    reason_ = AbortReason::kWrenchTimeout;
  } else if (joint_state_age_s_ > params_.joint_state_timeout_s) {
    reason_ = AbortReason::kJointStateTimeout;
  } else if (!(f_ext_n.norm() <= params_.force_limit_n)) {  // NaN trips too
    reason_ = AbortReason::kForceLimit;
  } else if (params_.q_min_rad.size() > 0) {
    if (q_rad.size() != params_.q_min_rad.size()) {
      throw std::invalid_argument("SafetyMonitor::Step: q has " + std::to_string(q_rad.size()) +
                                  " joints, the limits " +
                                  std::to_string(params_.q_min_rad.size()));
    }
    for (Eigen::Index i = 0; i < q_rad.size(); ++i) {
      if (!(q_rad[i] >= params_.q_min_rad[i] && q_rad[i] <= params_.q_max_rad[i])) {
        reason_ = AbortReason::kJointLimit;
        breached_joint_ = static_cast<int>(i);
        break;
      }
    }
  }
  return reason_;
}

}  // namespace ssg::control
