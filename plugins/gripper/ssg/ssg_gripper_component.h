#pragma once

#include <memory>
#include <string>

#include "ssg/framework/component.h"
#include "ssg/gripper/gripper_state_machine.h"
#include "ssg/gripper/motor_backend.h"
#include "ssg/msgs/types.h"

namespace ssg::gripper {

class TopicServoBackend;

/// `ssg.gripper.ssg`: the Soft ScoopGripper's hand control (thesis section 3.3.4,
/// Fig. 3.20) as a component, over a MotorBackend chosen by parameter.
///
/// Input `command` (ssg::msgs::GripperCommand, the thesis's /cmd-gripper): OPEN, CLOSE,
/// HOLD; an unknown enumerator is logged and ignored.
/// Output `status` (ssg::msgs::GripperMotorStatus, /motor-status) at `status_rate_hz`:
/// the state and both motors' positions and loads.
/// Parameters: see README.md. Backends: `ideal` (IdealServoBackend, a test double),
/// `topics` (TopicServoBackend: the servos on the bus, i.e. the simulator's MX-28
/// models through `servo_command` / `servo_status`); `dynamixel` (the Arbotix-M bus)
/// is to come, as a further MotorBackend selected in MakeBackend().
class SsgGripperComponent final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kGripper;
  static constexpr const char* kDescription =
      "Soft ScoopGripper hand control: the Fig. 3.20 state machine over a motor backend";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    std::string backend = "ideal";
    double control_rate_hz = 100.0;
    double status_rate_hz = 50.0;
    GripperStateMachine::Params hand;
    double ideal_obstacle_rad = -1.0;  // < 0: none
    double ideal_obstacle_stiffness_nm_per_rad = 2.0;

    template <typename Archive>
    void Describe(Archive* a);
  };

  SsgGripperComponent();
  void OnConfigure() override;

 private:
  std::unique_ptr<MotorBackend> MakeBackend();
  void OnCommand(const ssg_msgs_GripperCommand& msg);
  void OnFingerSetting(const ssg_msgs_GraspConfiguration& msg);
  void OnServoStatus(const ssg_msgs_ServoStatus& msg);
  void PublishStatus();

  Output<ssg_msgs_GripperMotorStatus>* status_ = nullptr;
  Output<ssg_msgs_ServoCommand>* servo_command_ = nullptr;
  TopicServoBackend* topic_backend_ = nullptr;  // backend_ when backend = topics
  Params p_;
  bool warned_bad_status_ = false;
  std::unique_ptr<MotorBackend> backend_;
  std::unique_ptr<GripperStateMachine> fsm_;
  GripperState last_state_ = GripperState::kFullExtended;
  double control_dt_s_ = 0.01;
  std::string frame_id_;  // the status has no frame; an empty, not a null, string
};

}  // namespace ssg::gripper
