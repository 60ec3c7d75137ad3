#include "tendon_servo.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ssg::sim::internal {

TendonServo::TendonServo(const ServoSpec& spec, double ratio)
    : spec_(spec), ratio_(ratio), limit_nm_(spec.stall_torque_nm) {}

void TendonServo::SetGoal(double goal_rad, double torque_limit_nm, const char* motor) {
  if (!std::isfinite(goal_rad) || !std::isfinite(torque_limit_nm)) {
    throw SimError(std::string("SetServoGoal(") + motor + "): goal " + std::to_string(goal_rad) +
                   " rad and torque limit " + std::to_string(torque_limit_nm) +
                   " N*m must be finite numbers");
  }
  goal_rad_ = std::clamp(goal_rad, 0.0, spec_.max_position_rad);
  limit_nm_ = std::clamp(torque_limit_nm, 0.0, spec_.stall_torque_nm);
}

double TendonServo::Update(double slide_m, double slide_mps) {
  shaft_rad_ = ratio_ * slide_m;
  velocity_radps_ = ratio_ * slide_mps;
  const double stall = spec_.stall_torque_nm;
  const double u = std::clamp(spec_.position_gain_nm_per_rad * (goal_rad_ - shaft_rad_) / stall,
                              -limit_nm_ / stall, limit_nm_ / stall);
  const double tau =
      std::clamp(stall * (u - velocity_radps_ / spec_.no_load_speed_radps), -limit_nm_, limit_nm_);
  return ratio_ * tau;
}

void TendonServo::AfterStep(double slide_m, double slide_mps, double tension_n) {
  shaft_rad_ = ratio_ * slide_m;
  velocity_radps_ = ratio_ * slide_mps;
  load_nm_ = std::max(0.0, tension_n) * spec_.pulley_radius_m;
}

ServoState TendonServo::state() const {
  ServoState s;
  s.position_rad = shaft_rad_;
  s.velocity_radps = velocity_radps_;
  s.load_nm = load_nm_;
  s.goal_rad = goal_rad_;
  s.torque_limit_nm = limit_nm_;
  return s;
}

}  // namespace ssg::sim::internal
