#pragma once

#include "ssg/sim/world.h"

namespace ssg::sim::internal {

/// A Dynamixel MX-28 in joint mode winding a tendon (thesis section 2), as the world
/// models it: the motor shaft is a slide joint of the hand (its position x [m] winds the
/// tendon, shaft angle phi = ratio x), with the rotor's reflected inertia as the joint's
/// armature; the tendon is a rope (a MuJoCo tendon length limit: it only pulls). This
/// class is the motor's electronics: a position loop with a torque limit driving a DC
/// motor on its torque-speed line,
///   u   = clamp(kp (goal - phi) / stall, -limit / stall, +limit / stall)
///   tau = clamp(stall (u - omega / omega_no_load), -limit, +limit),
/// applied to the slide joint as ratio * tau.
class TendonServo {
 public:
  TendonServo() = default;
  /// `ratio` [rad/m]: shaft angle per metre of the slide joint.
  TendonServo(const ServoSpec& spec, double ratio);

  /// Goal [rad] clamped to [0, max_position_rad], torque limit [N*m] to [0, stall].
  /// Throws SimError for a non-finite value.
  void SetGoal(double goal_rad, double torque_limit_nm, const char* motor);

  /// [N] force on the slide joint for the step about to be taken, from its position [m]
  /// and velocity [m/s].
  double Update(double slide_m, double slide_mps);
  /// After the step: the slide joint's state and the tendon's tension [N].
  void AfterStep(double slide_m, double slide_mps, double tension_n);

  ServoState state() const;
  double ratio() const { return ratio_; }

 private:
  ServoSpec spec_;
  double ratio_ = 1;
  double shaft_rad_ = 0;
  double velocity_radps_ = 0;
  double load_nm_ = 0;
  double goal_rad_ = 0;
  double limit_nm_ = 0;
};

}  // namespace ssg::sim::internal
