#include "topic_servo_backend.h"

#include <cmath>

namespace ssg::gripper {

void TopicServoBackend::Update(double /*dt_s*/) {
  // Sent every cycle: the stream doubles as the servos' heartbeat.
  ssg_msgs_ServoCommand c{};
  c.header.frame_id = const_cast<char*>("");
  c.finger_goal_rad = goal_[Index(Motor::kFinger)];
  c.finger_torque_limit_nm = limit_[Index(Motor::kFinger)];
  c.scoop_goal_rad = goal_[Index(Motor::kScoop)];
  c.scoop_torque_limit_nm = limit_[Index(Motor::kScoop)];
  out_.Publish(c);
}

bool TopicServoBackend::OnStatus(const ssg_msgs_ServoStatus& s) {
  const double v[] = {s.finger_position_rad, s.finger_load_nm, s.scoop_position_rad,
                      s.scoop_load_nm};
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  position_[Index(Motor::kFinger)] = s.finger_position_rad;
  load_[Index(Motor::kFinger)] = s.finger_load_nm;
  position_[Index(Motor::kScoop)] = s.scoop_position_rad;
  load_[Index(Motor::kScoop)] = s.scoop_load_nm;
  ++statuses_;
  return true;
}

}  // namespace ssg::gripper
