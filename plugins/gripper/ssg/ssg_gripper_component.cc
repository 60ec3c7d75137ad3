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

  const GripperStateMachine::Params d;
  DeclareString("backend", "ideal", {"ideal", "topics"},
                "motor backend: ideal (test double) or topics (servos on the bus: the "
                "simulator's); dynamixel to come");
  DeclareDouble("control_rate_hz", 100.0, 1.0, 1000.0, "Hz", "state machine and backend rate");
  DeclareDouble("status_rate_hz", 50.0, 0.1, 1000.0, "Hz", "rate of the status output");
  DeclareDouble("finger_closed_rad", d.finger_closed_rad, 0.1, 6.0, "rad",
                "finger motor closing position");
  DeclareDouble("scoop_wound_rad", d.scoop_wound_rad, 0.1, 6.0, "rad",
                "scoop motor wound position");
  DeclareDouble("contact_torque_nm", d.contact_torque_nm, 0.05, 3.1, "N*m",
                "finger load that means contact (Flexing -> Contact)");
  DeclareDouble("contact_debounce_s", d.contact_debounce_s, 0.0, 1.0, "s",
                "time the load must stay above the threshold");
  DeclareDouble("flexing_torque_limit_nm", d.flexing_torque_limit_nm, 0.1, 3.1, "N*m",
                "finger torque limit while flexing");
  DeclareDouble("max_torque_nm", d.max_torque_nm, 0.1, 3.1, "N*m",
                "finger torque limit reached at the end of Contact");
  DeclareDouble("torque_ramp_nm_per_s", d.torque_ramp_nm_per_s, 0.01, 100.0, "N*m/s",
                "increase of the finger torque limit in Contact");
  DeclareDouble("scoop_torque_limit_nm", d.scoop_torque_limit_nm, 0.1, 3.1, "N*m",
                "scoop torque limit while winding");
  DeclareDouble("scoop_clamp_torque_nm", d.scoop_clamp_torque_nm, -1.0, 3.1, "N*m",
                "the scoop's limit instead when the fingers close from above (finger_setting "
                "within 60 deg of C1); < 0 = scoop_torque_limit_nm always");
  DeclareDouble("open_torque_limit_nm", d.open_torque_limit_nm, 0.1, 3.1, "N*m",
                "torque limit of both motors while rewinding");
  DeclareDouble("ideal_obstacle_rad", -1.0, -1.0, 6.0, "rad",
                "ideal backend: finger shaft angle where an object is met; < 0 = none");
  DeclareDouble("ideal_obstacle_stiffness_nm_per_rad", 2.0, 0.0, 1000.0, "N*m/rad",
                "ideal backend: the object's stiffness at the finger shaft");
}

std::unique_ptr<MotorBackend> SsgGripperComponent::MakeBackend() {
  const std::string& name = parameters().GetString("backend");
  // Where the others plug in: "mujoco" -> a backend writing the simulator's actuator
  // topics; "dynamixel" -> the Arbotix-M serial bus. Both implement MotorBackend.
  if (name == "ideal") {
    auto b = std::make_unique<IdealServoBackend>();
    const double x = parameters().GetDouble("ideal_obstacle_rad");
    if (x >= 0) {
      b->set_obstacle(Motor::kFinger,
                      IdealServoBackend::Obstacle{
                          x, parameters().GetDouble("ideal_obstacle_stiffness_nm_per_rad")});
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
  GripperStateMachine::Params p;
  const auto& ps = parameters();
  p.finger_closed_rad = ps.GetDouble("finger_closed_rad");
  p.scoop_wound_rad = ps.GetDouble("scoop_wound_rad");
  p.contact_torque_nm = ps.GetDouble("contact_torque_nm");
  p.contact_debounce_s = ps.GetDouble("contact_debounce_s");
  p.flexing_torque_limit_nm = ps.GetDouble("flexing_torque_limit_nm");
  p.max_torque_nm = ps.GetDouble("max_torque_nm");
  p.torque_ramp_nm_per_s = ps.GetDouble("torque_ramp_nm_per_s");
  p.scoop_torque_limit_nm = ps.GetDouble("scoop_torque_limit_nm");
  p.scoop_clamp_torque_nm = ps.GetDouble("scoop_clamp_torque_nm");
  p.open_torque_limit_nm = ps.GetDouble("open_torque_limit_nm");
  backend_ = MakeBackend();
  try {
    fsm_ = std::make_unique<GripperStateMachine>(p, *backend_);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) + " (parameters contact_torque_nm = " +
                         std::to_string(p.contact_torque_nm) + ", flexing_torque_limit_nm = " +
                         std::to_string(p.flexing_torque_limit_nm) +
                         ", max_torque_nm = " + std::to_string(p.max_torque_nm) + ")");
  }
  control_dt_s_ = 1.0 / ps.GetDouble("control_rate_hz");
  DeclarePeriodic("control", ps.GetDouble("control_rate_hz"), [this] {
    fsm_->Step(control_dt_s_);
    if (fsm_->state() != last_state_) {
      Info("{} -> {}", ToString(last_state_), ToString(fsm_->state()));
      last_state_ = fsm_->state();
    }
  });
  DeclarePeriodic("status", ps.GetDouble("status_rate_hz"), [this] { PublishStatus(); });
}

void SsgGripperComponent::OnServoStatus(const ssg_msgs_ServoStatus& msg) {
  if (topic_backend_ == nullptr) return;
  if (!topic_backend_->OnStatus(msg) && !warned_bad_status_) {
    warned_bad_status_ = true;
    Warn("ignoring servo_status with a non-finite position or load (seq {}); keeping the last "
         "values (logged once)",
         msg.header.seq);
  }
}

void SsgGripperComponent::OnFingerSetting(const ssg_msgs_GraspConfiguration& msg) {
  if (!fsm_->SetFingerSetting(msg.theta_left_rad, msg.theta_right_rad)) {
    Warn("ignoring a finger setting with non-finite angles ({}, {} rad): the scoop keeps the "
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
