#pragma once

#include <array>
#include <cstdint>

#include "ssg/framework/component.h"
#include "ssg/gripper/motor_backend.h"
#include "ssg/msgs/types.h"

namespace ssg::gripper {

/// A MotorBackend whose servos are on the bus: each Update() publishes the goals and
/// torque limits as one ssg::msgs::ServoCommand, and the present values are those of
/// the latest ssg::msgs::ServoStatus (OnStatus). This is how the hand control drives
/// the simulator's MX-28 models (ssg.sim.mujoco's `servo_command` / `servo_status`);
/// any servo driver that speaks the same two messages fits.
class TopicServoBackend final : public MotorBackend {
 public:
  explicit TopicServoBackend(Output<ssg_msgs_ServoCommand>& out) : out_(out) {}

  void SetGoalPosition(Motor motor, double position_rad) override {
    goal_[Index(motor)] = position_rad;
  }
  void SetTorqueLimit(Motor motor, double torque_nm) override {
    limit_[Index(motor)] = torque_nm;
  }
  double PresentPosition(Motor motor) const override { return position_[Index(motor)]; }
  double PresentLoad(Motor motor) const override { return load_[Index(motor)]; }
  void Update(double dt_s) override;

  /// A status from the servos. Non-finite values are refused (returns false) and the
  /// previous ones kept.
  bool OnStatus(const ssg_msgs_ServoStatus& status);
  uint64_t statuses() const { return statuses_; }

 private:
  static size_t Index(Motor m) { return static_cast<size_t>(m); }
  Output<ssg_msgs_ServoCommand>& out_;
  std::array<double, 2> goal_{0.0, 0.0};
  std::array<double, 2> limit_{0.0, 0.0};
  std::array<double, 2> position_{0.0, 0.0};
  std::array<double, 2> load_{0.0, 0.0};
  uint64_t statuses_ = 0;
};

}  // namespace ssg::gripper
