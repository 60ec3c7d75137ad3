#include "ssg/gripper/ideal_servo_backend.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ssg::gripper {

IdealServoBackend::IdealServoBackend(const MotorModel& finger, const MotorModel& scoop) {
  for (const MotorModel* m : {&finger, &scoop}) {
    if (!(m->stall_torque_nm > 0) || !(m->no_load_speed_radps > 0) ||
        !(m->proportional_band_rad > 0) || !(m->free_load_nm_per_rad >= 0)) {
      throw std::invalid_argument(
          "IdealServoBackend: stall torque, no-load speed and proportional band must be > 0, "
          "free load >= 0");
    }
  }
  state(Motor::kFinger).model = finger;
  state(Motor::kScoop).model = scoop;
  for (auto& s : motors_) s.torque_limit_nm = s.model.stall_torque_nm;
}

void IdealServoBackend::set_obstacle(Motor motor, std::optional<Obstacle> obstacle) {
  state(motor).obstacle = obstacle;
}

void IdealServoBackend::SetGoalPosition(Motor motor, double position_rad) {
  State& s = state(motor);
  s.goal_rad = std::clamp(position_rad, 0.0, s.model.max_position_rad);
}

void IdealServoBackend::SetTorqueLimit(Motor motor, double torque_nm) {
  State& s = state(motor);
  s.torque_limit_nm = std::clamp(torque_nm, 0.0, s.model.stall_torque_nm);
}

double IdealServoBackend::PresentPosition(Motor motor) const { return state(motor).position_rad; }

double IdealServoBackend::Load(const State& s, double x) {
  double load = s.model.free_load_nm_per_rad * x;
  if (s.obstacle && x > s.obstacle->position_rad) {
    load += s.obstacle->stiffness_nm_per_rad * (x - s.obstacle->position_rad);
  }
  return load;
}

double IdealServoBackend::PresentLoad(Motor motor) const {
  const State& s = state(motor);
  return Load(s, s.position_rad);
}

void IdealServoBackend::Update(double dt_s) {
  if (!(dt_s > 0)) {
    throw std::invalid_argument("IdealServoBackend::Update: dt must be > 0 s, got " +
                                std::to_string(dt_s));
  }
  for (State& s : motors_) {
    const MotorModel& m = s.model;
    const double u = std::clamp((s.goal_rad - s.position_rad) / m.proportional_band_rad, -1.0, 1.0);
    // The servo's drive, like its output torque, is capped by the torque limit.
    const double drive = std::clamp(u, -s.torque_limit_nm / m.stall_torque_nm,
                                    s.torque_limit_nm / m.stall_torque_nm);
    const double load = Load(s, s.position_rad);
    double omega = m.no_load_speed_radps * (drive - load / m.stall_torque_nm);
    if (load >= s.torque_limit_nm && omega > 0) omega = 0.0;
    double next = s.position_rad + omega * dt_s;
    if (omega > 0) {
      // Quasi-static: never step past the goal, nor past the equilibrium where the
      // load equals the drive (so a stiff object cannot make the explicit step ring).
      next = std::min(next, std::max(s.goal_rad, s.position_rad));
      const double target_nm = drive * m.stall_torque_nm;
      double x_eq = m.free_load_nm_per_rad > 0 ? target_nm / m.free_load_nm_per_rad : 1e9;
      if (s.obstacle && x_eq > s.obstacle->position_rad) {
        x_eq = (target_nm + s.obstacle->stiffness_nm_per_rad * s.obstacle->position_rad) /
               (m.free_load_nm_per_rad + s.obstacle->stiffness_nm_per_rad);
      }
      next = std::min(next, std::max(x_eq, s.position_rad));
    } else if (omega < 0) {
      // The MX-28's 193:1 gearbox is not back-driven: reverse only towards the goal.
      next = std::max(next, std::min(s.goal_rad, s.position_rad));
    }
    s.position_rad = std::clamp(next, 0.0, m.max_position_rad);
  }
}

}  // namespace ssg::gripper
