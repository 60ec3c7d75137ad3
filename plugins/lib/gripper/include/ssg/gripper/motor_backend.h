#pragma once

namespace ssg::gripper {

/// The two actuators of the Soft ScoopGripper (thesis section 2, Fig. 3.19): one winds
/// the tendons of both fingers (through the differential), one the scoop's.
enum class Motor { kFinger = 0, kScoop = 1 };
/// "finger", "scoop".
const char* ToString(Motor motor);

/// What the hand control needs of its motors, modelled on a Dynamixel MX-28 in joint
/// mode behind an Arbotix-M: goal position, torque limit, present position and load.
/// Positions are the motor shaft angle [rad], 0 = fully extended, growing as the
/// tendons wind; loads [N*m] are positive when resisting the winding.
///
/// Implementations: IdealServoBackend (test double, no hardware); the simulator's
/// tendon actuators (issue 7, with the MuJoCo plugin) and the Arbotix-M/Dynamixel bus
/// (a later issue) implement the same interface.
class MotorBackend {
 public:
  virtual ~MotorBackend() = default;
  virtual void SetGoalPosition(Motor motor, double position_rad) = 0;
  /// [N*m] the servo will not push harder than this (MX-28: at most 3.1 N*m).
  virtual void SetTorqueLimit(Motor motor, double torque_nm) = 0;
  virtual double PresentPosition(Motor motor) const = 0;
  /// [N*m]
  virtual double PresentLoad(Motor motor) const = 0;
  /// One bus cycle: a simulated backend advances by `dt_s`; a hardware backend writes
  /// the pending goals and reads the present values.
  virtual void Update(double dt_s) = 0;
};

}  // namespace ssg::gripper
