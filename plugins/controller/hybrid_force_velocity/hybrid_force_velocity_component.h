#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"
#include "ssg/control/arm_controller.h"
#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"

namespace ssg::controller {

/// `ssg.controller.hybrid_force_velocity`: the one component that commands the arm,
/// at `rate_hz` (1 kHz) on the framework clock. It follows joint trajectories
/// (pre-grasp, lift, home) and runs the scoop grasp of thesis section 3.3.3. The phases,
/// the laws and the safety stop are ssg::control::ArmController's (a plain state
/// machine, tested without DDS); this component decodes the ports into its events,
/// publishes its outputs, and reads the URDF (the arm model, the sensor's tool).
///
/// Inputs:
/// - `joint_states` (JointState, 7 joints, best effort): measured q [rad], q̇ [rad/s]
///   (differentiated from q when absent), by name in any order (msgs::DecodeJointState).
/// - `wrench` (Wrench, best effort): the raw F/T reading in the sensor frame S, as the
///   wrench the tool exerts on the sensor (ssg/control/wrench_compensation.h).
/// - `trajectory` (JointTrajectory, optional): follow it, interpolated at `rate_hz`.
/// - `grasp_goal` (GraspConfiguration, optional): start a grasp from where the arm is
///   (the pre-grasp pose): approach_axis and alignment_angle_rad in `base_frame_id`;
///   the table plane is a parameter; the distance from the scoop edge to the object's
///   near face is the goal's `object_distance_m` when `has_object_distance` (finite,
///   >= 0, else refused with `bad_goal`), else the parameter `object_distance_m`.
/// - `command` (ControllerCommand, optional): HOLD, ABORT, RESET.
/// A new trajectory or goal preempts the one in execution (not in ABORTED).
///
/// Outputs:
/// - `joint_command` (JointState, best effort, every period): position target [rad]
///   and velocity feed-forward [rad/s] for a position-controlled arm (Smart Servo).
/// - `external_wrench` (Wrench, best effort, every period): ft_sensor - ft_inertial -
///   bias, base-frame axes, about the sensor origin.
/// - `controller_status` (ControllerStatus, reliable): at `status_rate_hz` and on
///   every phase change or refused command.
/// - `close_gripper` (GripperCommand, reliable): GRIPPER_CLOSE once per grasp, at the
///   object contact.
///
/// Safety: force limit, wrench and joint-state watchdogs, joint limits (SafetyMonitor),
/// and malformed input (NaN, wrong joint count, unknown names) put it in ABORTED: the
/// position is held at zero velocity, the gripper is left alone, the reason is on the
/// status, and only RESET leaves it. Parameters: README.md.
class HybridForceVelocityComponent final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kController;
  static constexpr const char* kDescription =
      "arm controller: joint trajectories and the hybrid force-velocity scoop of section 3.3.3";

  /// Every parameter of the component (README.md is generated from it): the transport's
  /// and the robot description's here, the controller's in `controller`.
  struct Params {
    double rate_hz = 1000.0;
    double status_rate_hz = 50.0;
    std::string urdf_file;
    std::string sensor_link = "ft_sensor";
    std::string base_frame_id = "base";
    bool negate_wrench = false;
    double tool_mass_kg = -1.0;
    Eigen::Vector3d tool_com_m = Eigen::Vector3d::Zero();
    std::array<double, 6> tool_inertia_kgm2{};
    control::ArmController::Params controller;

    template <typename Archive>
    void Describe(Archive* a);
  };

  HybridForceVelocityComponent();
  ~HybridForceVelocityComponent() override;
  void OnConfigure() override;
  void OnActivate() override;

 private:
  void OnJointState(const ssg_msgs_JointState& msg);
  void OnWrench(const ssg_msgs_Wrench& msg);
  void OnTrajectory(const ssg_msgs_JointTrajectory& msg);
  void OnGoal(const ssg_msgs_GraspConfiguration& msg);
  void OnCommand(const ssg_msgs_ControllerCommand& msg);
  /// Publishes and logs what the controller produced, in order.
  void Publish();
  void PublishStatus(const control::ArmController::Status& status);

  Output<ssg_msgs_JointState>* joint_command_ = nullptr;
  Output<ssg_msgs_Wrench>* external_wrench_ = nullptr;
  Output<ssg_msgs_ControllerStatus>* status_ = nullptr;
  Output<ssg_msgs_GripperCommand>* close_gripper_ = nullptr;

  Params p_;
  std::unique_ptr<arm::RobotModel> model_;
  std::unique_ptr<control::ArmController> controller_;
  std::vector<std::string> joint_names_;
  std::vector<char*> joint_name_ptrs_;
  std::string frame_empty_;
};

}  // namespace ssg::controller
