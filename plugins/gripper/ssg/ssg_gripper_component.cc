#include "ssg_gripper_component.h"

#include <stdexcept>

#include "ssg/framework/registry.h"
#include "ssg/gripper/ideal_servo_backend.h"
#include "topic_servo_backend.h"

namespace ssg::gripper {
namespace {

ssg_msgs_GripperState ToMsg(GripperState s) {
  switch (s) {
    case GripperState::kFullExtended:
      return ssg_msgs_GRIPPER_FULL_EXTENDED;
    case GripperState::kFlexing:
      return ssg_msgs_GRIPPER_FLEXING;
    case GripperState::kContact:
      return ssg_msgs_GRIPPER_CONTACT;
    case GripperState::kReadyToBeExtended:
      return ssg_msgs_GRIPPER_READY_TO_BE_EXTENDED;
    case GripperState::kFault:
      return ssg_msgs_GRIPPER_FAULT;
  }
  return ssg_msgs_GRIPPER_FAULT;
}

}  // namespace

template <typename Archive>
void SsgGripperComponent::Params::Describe(Archive* a) {
  a->Visit("backend", &backend,
           FieldInfo::OneOf({"ideal", "topics"},
                            "motor backend: ideal (test double) or topics (servos on the bus: the "
                            "simulator's); dynamixel to come"));
  a->Visit("control_rate_hz", &control_rate_hz,
           {"Hz", 1.0, 1000.0, "state machine and backend rate"});
  a->Visit("status_rate_hz", &status_rate_hz, {"Hz", 0.1, 1000.0, "rate of the status output"});
  a->Visit("", &hand);
  a->Visit(
      "ideal_obstacle_rad", &ideal_obstacle_rad,
      {"rad", -1.0, 6.0, "ideal backend: finger shaft angle where an object is met; < 0 = none"});
  a->Visit("ideal_obstacle_stiffness_nm_per_rad", &ideal_obstacle_stiffness_nm_per_rad,
           {"N*m/rad", 0.0, 1000.0, "ideal backend: the object's stiffness at the finger shaft"});
}

SsgGripperComponent::SsgGripperComponent() {
  DeclareInput<ssg_msgs_GripperCommand>(
      "command", Qos::Reliable(10),
      [this](const ssg_msgs_GripperCommand& m, const SampleInfo&) { OnCommand(m); });
  status_ = &DeclareOutput<ssg_msgs_GripperMotorStatus>("status", Qos::Reliable(10));
  // Backend `topics`: the servos on the bus (the simulator's, or any driver speaking
  // ServoCommand / ServoStatus). Unused with the ideal backend.
  servo_command_ = &DeclareOutput<ssg_msgs_ServoCommand>("servo_command", Qos::Reliable(10));
  // The dovetail setting the hand will close with (the task's finger_setting): chooses
  // the scoop's winding torque (scoop_clamp_torque_nm from above).
  DeclareOptionalInput<ssg_msgs_GraspConfiguration>(
      "finger_setting", Qos::Reliable(10),
      [this](const ssg_msgs_GraspConfiguration& m, const SampleInfo&) { OnFingerSetting(m); });
  DeclareOptionalInput<ssg_msgs_ServoStatus>(
      "servo_status", Qos::Sensor(),
      [this](const ssg_msgs_ServoStatus& m, const SampleInfo&) { OnServoStatus(m); });

  DeclareParams("", &p_);
}

std::unique_ptr<MotorBackend> SsgGripperComponent::MakeBackend() {
  const std::string& name = p_.backend;
  // Where the others plug in: "mujoco" -> a backend writing the simulator's actuator
  // topics; "dynamixel" -> the Arbotix-M serial bus. Both implement MotorBackend.
  if (name == "ideal") {
    auto b = std::make_unique<IdealServoBackend>();
    if (p_.ideal_obstacle_rad >= 0) {
      b->set_obstacle(Motor::kFinger,
                      IdealServoBackend::Obstacle{p_.ideal_obstacle_rad,
                                                  p_.ideal_obstacle_stiffness_nm_per_rad});
    }
    return b;
  }
  if (name == "topics") {
    auto b = std::make_unique<TopicServoBackend>(*servo_command_);
    topic_backend_ = b.get();
    return b;
  }
  throw ParameterError("parameter 'backend' = \"" + name +
                       "\" has no implementation in this build; use \"ideal\" or \"topics\"");
}

void SsgGripperComponent::OnConfigure() {
  const GripperStateMachine::Params& p = p_.hand;
  backend_ = MakeBackend();
  try {
    fsm_ = std::make_unique<GripperStateMachine>(p, *backend_);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) + " (parameters contact_torque_nm = " +
                         std::to_string(p.contact_torque_nm) + ", flexing_torque_limit_nm = " +
                         std::to_string(p.flexing_torque_limit_nm) +
                         ", max_torque_nm = " + std::to_string(p.max_torque_nm) + ")");
  }
  control_dt_s_ = 1.0 / p_.control_rate_hz;
  DeclarePeriodic("control", p_.control_rate_hz, [this] {
    fsm_->Step(control_dt_s_);
    if (fsm_->state() != last_state_) {
      Info("{} -> {}", ToString(last_state_), ToString(fsm_->state()));
      last_state_ = fsm_->state();
    }
  });
  DeclarePeriodic("status", p_.status_rate_hz, [this] { PublishStatus(); });
}

void SsgGripperComponent::OnServoStatus(const ssg_msgs_ServoStatus& msg) {
  if (topic_backend_ == nullptr) return;
  if (!topic_backend_->OnStatus(msg) && !warned_bad_status_) {
    warned_bad_status_ = true;
    Warn(
        "ignoring servo_status with a non-finite position or load (seq {}); keeping the last "
        "values (logged once)",
        msg.header.seq);
  }
}

void SsgGripperComponent::OnFingerSetting(const ssg_msgs_GraspConfiguration& msg) {
  if (!fsm_->SetFingerSetting(msg.theta_left_rad, msg.theta_right_rad)) {
    Warn(
        "ignoring a finger setting with non-finite angles ({}, {} rad): the scoop keeps the "
        "winding torque of the last one",
        msg.theta_left_rad, msg.theta_right_rad);
    return;
  }
  Info("finger setting {:.3f}, {:.3f} rad: fingers close {}, the scoop winds with {:.2f} N*m",
       msg.theta_left_rad, msg.theta_right_rad,
       fsm_->fingers_from_above() ? "from above" : "from the sides",
       fsm_->scoop_winding_limit_nm());
}

void SsgGripperComponent::OnCommand(const ssg_msgs_GripperCommand& msg) {
  GripperCommand command;
  switch (msg.command) {
    case ssg_msgs_GRIPPER_OPEN:
      command = GripperCommand::kOpen;
      break;
    case ssg_msgs_GRIPPER_CLOSE:
      command = GripperCommand::kClose;
      break;
    case ssg_msgs_GRIPPER_HOLD:
      command = GripperCommand::kHold;
      break;
    default:
      Warn(
          "ignoring command with unknown value {} (known: 0 OPEN, 1 CLOSE, 2 HOLD; a newer "
          "writer?), state stays {}",
          static_cast<int>(msg.command), ToString(fsm_->state()));
      return;
  }
  if (!fsm_->Command(command)) {
    Warn("ignoring {} in state {}: close applies only from FULL_EXTENDED", ToString(command),
         ToString(fsm_->state()));
    return;
  }
  Info("command {} -> state {}", ToString(command), ToString(fsm_->state()));
  last_state_ = fsm_->state();
}

void SsgGripperComponent::PublishStatus() {
  ssg_msgs_GripperMotorStatus s{};
  dds::Borrow(s.header.frame_id, frame_id_);
  s.state = ToMsg(fsm_->state());
  s.finger_position_rad = backend_->PresentPosition(Motor::kFinger);
  s.finger_torque_nm = backend_->PresentLoad(Motor::kFinger);
  s.scoop_position_rad = backend_->PresentPosition(Motor::kScoop);
  s.scoop_torque_nm = backend_->PresentLoad(Motor::kScoop);
  status_->Publish(s);
}

}  // namespace ssg::gripper

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::gripper::SsgGripperComponent>("ssg.gripper.ssg");
}
