#pragma once

#include <array>
#include <optional>

#include "ssg/gripper/motor_backend.h"

namespace ssg::gripper {

/// A deterministic servo model, a TEST DOUBLE: for unit tests and for running the
/// gripper plugin with neither hardware nor simulator. It is not a model of the hand's
/// mechanics (no tendon, no finger dynamics): the physics comes with the simulator.
///
/// Each motor follows a quasi-static DC-motor law (no inertia), MX-28 figures:
///   u     = clamp((goal - x) / proportional_band, -1, 1)        the servo's P law
///   load  = free_load + [x > obstacle] stiffness (x - obstacle)  resisting the winding
///   omega = no_load_speed (u - load / stall_torque)             linear torque-speed curve
/// and the motor cannot push past its torque limit: while moving into a load at or above
/// the limit it stalls (omega <= 0, so it is not back-driven either). An optional
/// obstacle is where the finger meets an object, with the object's stiffness seen at
/// the motor shaft.
class IdealServoBackend final : public MotorBackend {
 public:
  struct MotorModel {
    double stall_torque_nm = 3.1;                     ///< [N*m] MX-28 at 12 V
    double no_load_speed_radps = 11.938052083641214;  ///< [rad/s] 684 deg/s
    double proportional_band_rad = 0.05;  ///< [rad] error for full drive (droop 0.016 rad per N*m)
    double free_load_nm_per_rad = 0.08;   ///< [N*m/rad] tendon + finger elasticity, no object
    double max_position_rad = 6.0;        ///< [rad] mechanical end of the winding
  };
  struct Obstacle {
    double position_rad;          ///< [rad] shaft angle where the contact starts
    double stiffness_nm_per_rad;  ///< [N*m/rad] at the shaft
  };

  IdealServoBackend() : IdealServoBackend(MotorModel{}, MotorModel{}) {}
  IdealServoBackend(const MotorModel& finger, const MotorModel& scoop);

  void set_obstacle(Motor motor, std::optional<Obstacle> obstacle);

  void SetGoalPosition(Motor motor, double position_rad) override;
  void SetTorqueLimit(Motor motor, double torque_nm) override;
  double PresentPosition(Motor motor) const override;
  double PresentLoad(Motor motor) const override;
  void Update(double dt_s) override;

  double goal_position(Motor motor) const { return state(motor).goal_rad; }
  double torque_limit(Motor motor) const { return state(motor).torque_limit_nm; }

 private:
  struct State {
    MotorModel model;
    std::optional<Obstacle> obstacle;
    double position_rad = 0.0;
    double goal_rad = 0.0;
    double torque_limit_nm = 3.1;
  };
  State& state(Motor m) { return motors_[static_cast<int>(m)]; }
  const State& state(Motor m) const { return motors_[static_cast<int>(m)]; }
  static double Load(const State& s, double position_rad);

  std::array<State, 2> motors_;
};

}  // namespace ssg::gripper
