#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"
#include "ssg/control/damped_least_squares.h"
#include "ssg/control/hybrid_force_velocity.h"
#include "ssg/control/safety_monitor.h"
#include "ssg/control/wrench_compensation.h"
#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"
#include "trajectory_follower.h"

namespace ssg::controller {

/// `ssg.controller.hybrid_force_velocity`: the one component that commands the arm,
/// at `rate_hz` (1 kHz) on the framework clock. It follows joint trajectories
/// (pre-grasp, lift, home) and runs the scoop grasp of thesis section 3.3.3: bias the
/// F/T sensor at rest, descend with the force set point f(h), slide on the table at
/// F_n = 1 N with the tilt of eq. 3.3.9, detect the object, close the gripper while
/// still sliding (3.3.4), slide 2 s more. The laws are ssg::control's; this component
/// adds the arm's kinematics (ssg::arm), the transport, the phases and the safety stop.
///
/// Inputs:
/// - `joint_states` (JointState, 7 joints, best effort): measured q [rad], q̇ [rad/s]
///   (differentiated from q when absent).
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
/// and malformed input (NaN, wrong joint count) put it in ABORTED: the position is
/// held at zero velocity, the gripper is left alone, the reason is on the status, and
/// only RESET leaves it. Parameters: README.md.
class HybridForceVelocityComponent final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kController;
  static constexpr const char* kDescription =
      "arm controller: joint trajectories and the hybrid force-velocity scoop of section 3.3.3";

  /// Every parameter of the component (README.md is generated from it).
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
    Eigen::Vector3d gravity_mps2{0, 0, -9.81};
    double acceleration_filter_tau_s = 0.02;
    double table_height_m = -0.02;
    Eigen::Vector3d table_normal = Eigen::Vector3d::UnitZ();
    double object_distance_m = 0.03;
    double max_approach_misalignment_rad = 0.35;
    control::HybridForceVelocityController::Params law;
    control::BiasEstimator::Params bias;
    double bias_timeout_s = 3.0;
    control::SafetyMonitor::Params safety;
    control::DampedLeastSquares::Params dls;
    double cartesian_velocity_scale = 0.5;
    double trajectory_start_tolerance_rad = 0.05;
    double trajectory_blend_s = 0.2;
    double trajectory_velocity_tolerance = 0.05;
    double max_trajectory_delay_s = 2.0;

    template <typename Archive>
    void Describe(Archive* a);
  };

  HybridForceVelocityComponent();
  ~HybridForceVelocityComponent() override;
  void OnConfigure() override;
  void OnActivate() override;

 private:
  enum class Phase {
    kWaiting,
    kIdle,
    kTrajectory,
    kHold,
    kBias,
    kDescend,
    kSlide,
    kPostContactSlide,
    kDone,
    kFailed,
    kAborted
  };

  /// Kinematics at the measured joint positions.
  struct Kinematics {
    Eigen::Isometry3d X_B_S, X_B_H;
    Eigen::Matrix<double, 6, arm::kNumJoints> J_S;     ///< sensor origin, rows [v; ω]
    Eigen::Matrix<double, 6, arm::kNumJoints> Jdot_S;  ///< its time derivative along q̇
  };

  void OnJointState(const ssg_msgs_JointState& msg);
  void OnWrench(const ssg_msgs_Wrench& msg);
  void OnTrajectory(const ssg_msgs_JointTrajectory& msg);
  void OnGoal(const ssg_msgs_GraspConfiguration& msg);
  void OnCommand(const ssg_msgs_ControllerCommand& msg);
  void Tick();
  void StepGrasp(double dt_s, const Kinematics& k, const control::Wrench6& f_ext_B);
  Kinematics ComputeKinematics() const;
  /// Height of the scoop's lowest point above the table, tilt about the goal's axis.
  double HeightAboveTable(const Eigen::Isometry3d& X_B_H) const;
  double MeasuredAlpha(const Eigen::Isometry3d& X_B_H) const;

  static ssg_msgs_ControllerPhase PhaseToMsg(Phase phase);
  void Enter(Phase phase, const std::string& detail);
  void Abort(const std::string& reason, const std::string& detail);
  void Fail(const std::string& reason, const std::string& detail);
  void Reject(int64_t stamp_ns, const std::string& code, const std::string& text);
  bool AcceptsCommands(int64_t stamp_ns, const char* what);
  void PublishJointCommand();
  void PublishExternalWrench(const control::Wrench6& f_ext_B);
  void PublishStatus();

  // Ports.
  Output<ssg_msgs_JointState>* joint_command_ = nullptr;
  Output<ssg_msgs_Wrench>* external_wrench_ = nullptr;
  Output<ssg_msgs_ControllerStatus>* status_ = nullptr;
  Output<ssg_msgs_GripperCommand>* close_gripper_ = nullptr;

  // Configuration.
  Params p_;
  std::unique_ptr<arm::RobotModel> model_;
  Eigen::Isometry3d X_7_sensor_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> scoop_corners_H_;  // underside of the scoop plate, in {H}
  std::unique_ptr<control::WrenchCompensator> compensator_;
  std::unique_ptr<control::BiasEstimator> bias_;
  std::unique_ptr<control::HybridForceVelocityController> law_;
  std::unique_ptr<control::DampedLeastSquares> dls_;
  std::unique_ptr<control::SafetyMonitor> monitor_;
  TrajectoryFollower::Limits trajectory_limits_;
  std::vector<std::string> joint_names_;
  std::vector<char*> joint_name_ptrs_;
  Eigen::Vector3d table_normal_ = Eigen::Vector3d::UnitZ();
  double table_offset_m_ = 0;  // n . p on the table plane
  /// The grasp in execution's: the goal's object_distance_m, or the parameter's.
  double goal_object_distance_m_ = 0.03;
  double period_s_ = 1e-3;
  double status_period_s_ = 0.02;

  // Measurements.
  bool have_q_ = false, have_wrench_ = false;
  arm::JointVector q_meas_ = arm::JointVector::Zero();
  arm::JointVector qd_meas_ = arm::JointVector::Zero();
  arm::JointVector qdd_meas_ = arm::JointVector::Zero();
  int64_t last_joint_stamp_ns_ = -1;
  control::Wrench6 raw_wrench_S_ = control::Wrench6::Zero();

  // Command.
  bool have_command_ = false;
  arm::JointVector q_cmd_ = arm::JointVector::Zero();
  arm::JointVector qd_cmd_ = arm::JointVector::Zero();
  std::optional<TrajectoryFollower> follower_;
  int64_t trajectory_start_ns_ = 0;

  // Grasp.
  control::HybridForceVelocityController::Goal goal_;
  control::HybridForceVelocityController::Output law_out_;
  bool law_active_ = false;  // the law still moves the arm (also while ramping down)
  bool close_sent_ = false;
  Eigen::Vector3d p_H_descent_start_ = Eigen::Vector3d::Zero();
  double height_m_ = 0, alpha_rad_ = 0;

  // State and status.
  Phase phase_ = Phase::kWaiting;
  double phase_time_s_ = 0;
  int64_t last_tick_ns_ = -1;
  int64_t next_status_ns_ = 0;
  std::string reason_, detail_, rejection_;
  int64_t command_stamp_ns_ = 0, rejected_stamp_ns_ = 0;
  std::string frame_empty_;
};

}  // namespace ssg::controller
