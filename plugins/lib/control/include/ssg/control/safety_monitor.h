#pragma once

#include <Eigen/Core>

#include "ssg/control/types.h"

namespace ssg::control {

/// Why the controller stopped the arm (issue 7, "Safety").
enum class AbortReason {
  kNone,
  kForceLimit,         ///< |external force| above the limit
  kWrenchTimeout,      ///< no wrench sample for longer than the timeout
  kJointStateTimeout,  ///< no joint state for longer than the timeout
  kJointLimit,         ///< a joint outside its position limits
};
/// "none", "force_limit", "wrench_timeout", "joint_state_timeout", "joint_limit".
const char* ToString(AbortReason reason);

/// Latching safety checks of the controller: once tripped it keeps reporting the first
/// reason until Reset(), so an abort cannot be cleared by the next good sample. On a
/// trip the controller commands zero joint velocity and leaves the fingers as they are.
class SafetyMonitor {
 public:
  struct Params {
    double force_limit_n = 15.0;     // the slide holds 1 N, the descent < 5 N
    double wrench_timeout_s = 0.05;  // 50 periods at 1 kHz
    double joint_state_timeout_s = 0.05;
    Eigen::VectorXd q_min_rad;  ///< empty: no position check (from the robot model)
    Eigen::VectorXd q_max_rad;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("force_limit_n", &force_limit_n,
               {"N", 0.1, 500.0, "ABORTED force_limit above this |external force|"});
      a->Visit("wrench_timeout_s", &wrench_timeout_s,
               {"s", 1e-3, 10.0, "ABORTED wrench_timeout after this long without a wrench"});
      a->Visit(
          "joint_state_timeout_s", &joint_state_timeout_s,
          {"s", 1e-3, 10.0, "ABORTED joint_state_timeout after this long without a joint state"});
    }
  };

  /// Throws std::invalid_argument on non-positive limits/timeouts or mismatched sizes.
  explicit SafetyMonitor(const Params& params);

  /// Call when a wrench / joint state sample arrives: restarts its watchdog.
  void OnWrench() { wrench_age_s_ = 0.0; }
  void OnJointState() { joint_state_age_s_ = 0.0; }

  /// Ages the watchdogs by `dt_s` and checks the latest values. The watchdogs run from
  /// construction / Reset(), so a stream that never starts trips them too.
  AbortReason Step(double dt_s, const Eigen::Vector3d& f_ext_n, const Eigen::VectorXd& q_rad);

  AbortReason reason() const { return reason_; }
  bool tripped() const { return reason_ != AbortReason::kNone; }
  /// Index of the joint that breached its limit (-1 if none).
  int breached_joint() const { return breached_joint_; }
  double wrench_age_s() const { return wrench_age_s_; }
  double joint_state_age_s() const { return joint_state_age_s_; }
  void Reset();

 private:
  Params params_;
  double wrench_age_s_ = 0.0;
  double joint_state_age_s_ = 0.0;
  AbortReason reason_ = AbortReason::kNone;
  int breached_joint_ = -1;
};

}  // namespace ssg::control
