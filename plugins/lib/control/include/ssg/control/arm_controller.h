#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"
#include "ssg/control/damped_least_squares.h"
#include "ssg/control/hybrid_force_velocity.h"
#include "ssg/control/safety_monitor.h"
#include "ssg/control/trajectory_follower.h"
#include "ssg/control/types.h"
#include "ssg/control/wrench_compensation.h"
#include "ssg/param_fields.h"

namespace ssg::control {

/// The arm controller of the scoop grasp as a plain state machine, with no transport
/// in it: events in (On*, Tick), outputs out (TakeOutputs), in the manner of
/// ssg::task::ScoopGraspTask. Time is the framework clock in nanoseconds, passed to
/// every call. The plugin `ssg.controller.hybrid_force_velocity` decodes its ports into
/// these calls and publishes the outputs; the tests drive it with a fake arm.
///
/// It follows joint trajectories (pre-grasp, lift, home) and runs the grasp of thesis
/// section 3.3.3: take the F/T bias at rest (eqs. 3.3.5-3.3.8), descend with the force
/// set point f(h) (Fig. 3.16), slide on the table at F_n = 1 N with the tilt of eq.
/// 3.3.9, detect the object, ask for the gripper to close while still sliding (3.3.4),
/// slide 2 s more. One period (Tick): forward kinematics at the measured q ->
/// SensorMotion -> WrenchCompensator -> SafetyMonitor -> the phase's work
/// (TrajectoryFollower, BiasEstimator, or HybridForceVelocityController and
/// DampedLeastSquares on the hand's Jacobian at the commanded joints) -> the joint
/// command and the external wrench.
///
/// Phases: WAITING (no joint state or wrench yet) -> IDLE (holds the measured
/// position); a trajectory: TRAJECTORY -> HOLD at its end; a goal: BIAS -> DESCEND ->
/// SLIDE -> POST_CONTACT_SLIDE (close requested once) -> DONE at rest, or FAILED
/// (table_not_found, object_not_found, bias_not_settled). A safety trip, a malformed
/// input or ABORT: ABORTED, which holds the last commanded position at zero velocity,
/// asks nothing of the gripper and latches until RESET.
///
/// Why it links ssg::arm instead of taking an injected kinematics interface: every
/// period needs the iiwa's forward kinematics at the sensor and at the hand, the sensor
/// Jacobian and its derivative, the hand Jacobian at the commanded joints, the joint
/// limits and the scoop plate's corners (ssg::arm::GripperShapes). An interface would
/// repeat arm::RobotModel's API with that one implementation, and the behaviour worth
/// testing (the tilt about the scoop hinge, the height of the plate's lowest corner)
/// is the real model's. So it is a second target, `ssg::control_arm`, beside the laws
/// of `ssg::control`, which stay free of any arm model (as ssg::task links ssg::arm).
class ArmController {
 public:
  /// The phases, in the order and with the names of the message enum
  /// ssg_msgs_ControllerPhase (the plugin maps them one to one).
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

  struct Params {
    /// Set by the plugin from its own parameters (rate_hz, status_rate_hz,
    /// base_frame_id), so they are not described here.
    double period_s = 1e-3;
    double status_period_s = 0.02;
    std::string base_frame_id = "base";

    Eigen::Vector3d gravity_mps2{0, 0, -9.81};
    double acceleration_filter_tau_s = 0.02;
    double table_height_m = -0.02;
    Eigen::Vector3d table_normal = Eigen::Vector3d::UnitZ();
    double object_distance_m = 0.03;
    double max_approach_misalignment_rad = 0.35;
    HybridForceVelocityController::Params law;
    BiasEstimator::Params bias;
    double bias_timeout_s = 3.0;
    SafetyMonitor::Params safety;  ///< its joint limits are the model's
    DampedLeastSquares::Params dls;
    double cartesian_velocity_scale = 0.5;
    double trajectory_start_tolerance_rad = 0.05;
    double trajectory_blend_s = 0.2;
    double trajectory_velocity_tolerance = 0.05;
    double max_trajectory_delay_s = 2.0;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("gravity_mps2", &gravity_mps2, {"m/s^2", -20.0, 20.0, "gravity in the base frame"});
      a->Visit("acceleration_filter_tau_s", &acceleration_filter_tau_s,
               {"s", 0.0, 1.0, "low-pass of q̈ (differentiated q̇) for the inertial compensation"});
      a->Visit("table_height_m", &table_height_m,
               CellQuantity({"m", -2.0, 2.0,
                             "table plane: the point (0, 0, table_height_m) of the base frame "
                             "lies on it"}));
      a->Visit("table_normal", &table_normal,
               CellQuantity(
                   {"", -1.0, 1.0, "table normal in the base frame, pointing up (normalised)"}));
      a->Visit("object_distance_m", &object_distance_m,
               {"m", 0.0, 1.0,
                "x-y distance from the scoop tip to the object at the descent start when the "
                "goal has none (d of eq. 3.3.9; the pre-grasp of section 3.3.2 leaves 3 cm)"});
      a->Visit("max_approach_misalignment_rad", &max_approach_misalignment_rad,
               {"rad", 0.0, M_PI,
                "refuse a goal whose approach axis is further than this from the hand's {H} y"});
      a->Visit("", &law);  // the hybrid force-velocity law (docs/control.md)
      a->Visit("bias", &bias);
      a->Visit(
          "bias_timeout_s", &bias_timeout_s,
          {"s", 0.05, 60.0, "FAILED bias_not_settled if no window at rest completes within this"});
      a->Visit("", &safety);
      a->Visit("", &dls);
      a->Visit("cartesian_velocity_scale", &cartesian_velocity_scale,
               {"", 0.01, 1.0, "share of the joint velocity limits allowed in Cartesian control"});
      a->Visit("trajectory_start_tolerance_rad", &trajectory_start_tolerance_rad,
               {"rad", 0.0, 1.0,
                "a trajectory starting at t = 0 must start this close to the commanded position"});
      a->Visit("trajectory_blend_s", &trajectory_blend_s,
               {"s", 0.0, 5.0, "the start offset of a trajectory is blended out over this"});
      a->Visit("trajectory_velocity_tolerance", &trajectory_velocity_tolerance,
               {"", 0.0, 1.0, "relative slack on the joint velocity limits for trajectories"});
      a->Visit("max_trajectory_delay_s", &max_trajectory_delay_s,
               {"s", 0.0, 60.0, "refuse a trajectory stamped further in the future than this"});
    }
  };

  /// What the controller reads of a grasp goal (ssg_msgs_GraspConfiguration).
  struct GraspGoal {
    int64_t stamp_ns = 0;  ///< identifies the grasp on the status (command_stamp_ns)
    std::string frame_id;  ///< of approach_axis; empty = base_frame_id
    std::string name;      ///< the configuration's, for the log
    uint32_t object_id = 0;
    Eigen::Vector3d approach_axis = Eigen::Vector3d::Zero();  ///< projected into the table
    double alignment_angle_rad = 0.0;                         ///< α* of eq. 3.3.9
    /// [m] x-y distance from the scoop edge to the object's near face for this grasp;
    /// none: Params::object_distance_m.
    std::optional<double> object_distance_m;
  };

  enum class Command { kHold, kAbort, kReset };

  /// The controller_status message's values (but missed_deadlines, the executor's).
  struct Status {
    Phase phase = Phase::kWaiting;
    std::string reason;     ///< FAILED / ABORTED: the typed reason
    std::string detail;     ///< the reason with its values, or the progress
    std::string rejection;  ///< "<code>: <text>" of the last refused command
    int64_t command_stamp_ns = 0;
    int64_t rejected_stamp_ns = 0;
    double force_setpoint_n = 0.0;
    double normal_force_n = 0.0;
    bool table_contact = false;
    double height_m = 0.0;  ///< of the scoop plate's lowest corner above the table
    double slide_distance_m = 0.0;
    double alpha_rad = 0.0;
    bool close_sent = false;
    double tracking_error_rad = 0.0;  ///< max |q_command - q_measured|
    double wrench_age_s = 0.0;
    double joint_state_age_s = 0.0;
  };

  /// One thing to publish or log, in the order it happened.
  struct Output {
    enum class Kind {
      kJointCommand,    ///< q_rad, qd_radps: every period from IDLE on
      kExternalWrench,  ///< wrench_B: every period
      kStatus,          ///< status: on every change and at status_period_s
      kCloseGripper,    ///< once per grasp, at the object contact
      kInfo,            ///< text
      kWarning,         ///< text
    };
    Kind kind = Kind::kInfo;
    arm::JointVector q_rad = arm::JointVector::Zero();
    arm::JointVector qd_radps = arm::JointVector::Zero();
    /// ft_sensor - ft_inertial - bias, base-frame axes, about the sensor origin.
    Wrench6 wrench_B = Wrench6::Zero();
    Status status;
    std::string text;
  };

  /// `model` must outlive the controller. `X_flange_sensor` is the F/T sensor frame S
  /// in the flange frame and `tool` what hangs below it, in S (ReadSensorTool). Throws
  /// std::invalid_argument naming the parameter for a zero table normal, contact
  /// thresholds the law refuses, a bias timeout shorter than the bias window.
  ArmController(const Params& params, const arm::RobotModel& model,
                const Eigen::Isometry3d& X_flange_sensor, const ToolInertia& tool);

  /// Back to WAITING, as at the plugin's activation: the streams must start again.
  void Activate();

  /// A measured joint state in the model's joint order; `qd_radps` absent: q̇ is
  /// differentiated from the stamps. A value that is not finite: ABORTED bad_joint_state.
  void OnJointState(int64_t now_ns, int64_t stamp_ns, const arm::JointVector& q_rad,
                    const std::optional<arm::JointVector>& qd_radps);
  /// A joint state that could not be decoded: ABORTED bad_joint_state with `why`.
  void OnJointStateRefused(int64_t now_ns, const std::string& why);
  /// The raw F/T reading in S, as the wrench the tool exerts on the sensor. A value
  /// that is not finite: ABORTED bad_wrench.
  void OnWrench(int64_t now_ns, const Wrench6& raw_S);
  /// A trajectory stamped `stamp_ns` (when it starts; now if earlier), in the model's
  /// joint order; `has_velocities` false: linear interpolation.
  void OnTrajectory(int64_t now_ns, int64_t stamp_ns, std::vector<TrajectoryFollower::Point> points,
                    bool has_velocities);
  /// A trajectory that could not be decoded: rejected bad_trajectory with `why`.
  void OnTrajectoryRefused(int64_t now_ns, int64_t stamp_ns, const std::string& why);
  void OnGoal(int64_t now_ns, const GraspGoal& goal);
  /// `why`: the sender's reason, for the status detail.
  void OnCommand(int64_t now_ns, int64_t stamp_ns, Command command, const std::string& why);
  /// One control period.
  void Tick(int64_t now_ns);

  /// The outputs due since the last call, in order.
  std::vector<Output> TakeOutputs();

  Phase phase() const { return phase_; }
  /// The values a status published now would carry.
  Status status() const;
  const Params& params() const { return p_; }

 private:
  /// Kinematics at the measured joint positions.
  struct Kinematics {
    Eigen::Isometry3d X_B_S, X_B_H;
    Eigen::Matrix<double, 6, arm::kNumJoints> J_S;     ///< sensor origin, rows [v; ω]
    Eigen::Matrix<double, 6, arm::kNumJoints> Jdot_S;  ///< its time derivative along q̇
  };

  bool AcceptsCommands(int64_t now_ns, int64_t stamp_ns, const char* what);
  void StartWhenStreamsArrive(int64_t now_ns);
  void CheckSafety(int64_t now_ns, double dt_s, const Wrench6& f_ext_B);
  void StepTrajectory(int64_t now_ns);
  void StepBias(int64_t now_ns, double dt_s, const Kinematics& k, const SensorMotion& motion);
  void StepGrasp(int64_t now_ns, double dt_s, const Kinematics& k, const Wrench6& f_ext_B);
  void ReportLawPhase(int64_t now_ns, HybridForceVelocityController::Phase before);
  Kinematics ComputeKinematics() const;
  /// Height of the scoop's lowest point above the table, tilt about the goal's axis.
  double HeightAboveTable(const Eigen::Isometry3d& X_B_H) const;
  double MeasuredAlpha(const Eigen::Isometry3d& X_B_H) const;

  void Enter(int64_t now_ns, Phase phase, const std::string& detail);
  void Abort(int64_t now_ns, const std::string& reason, const std::string& detail);
  void Fail(int64_t now_ns, const std::string& reason, const std::string& detail);
  void Reject(int64_t now_ns, int64_t stamp_ns, const std::string& code, const std::string& text);
  void EmitStatus(int64_t now_ns);
  void Emit(Output::Kind kind, std::string text = {});

  // Configuration.
  Params p_;
  const arm::RobotModel& model_;
  Eigen::Isometry3d X_7_sensor_;
  std::vector<Eigen::Vector3d> scoop_corners_H_;  // underside of the scoop plate, in {H}
  Eigen::Vector3d table_normal_;
  double table_offset_m_;  // n . p on the table plane
  WrenchCompensator compensator_;
  HybridForceVelocityController law_;
  BiasEstimator bias_;
  SafetyMonitor monitor_;
  DampedLeastSquares dls_;
  TrajectoryFollower::Limits trajectory_limits_;

  // Measurements.
  bool have_q_ = false, have_wrench_ = false;
  arm::JointVector q_meas_ = arm::JointVector::Zero();
  arm::JointVector qd_meas_ = arm::JointVector::Zero();
  arm::JointVector qdd_meas_ = arm::JointVector::Zero();
  int64_t last_joint_stamp_ns_ = -1;
  Wrench6 raw_wrench_S_ = Wrench6::Zero();

  // Command.
  bool have_command_ = false;
  arm::JointVector q_cmd_ = arm::JointVector::Zero();
  arm::JointVector qd_cmd_ = arm::JointVector::Zero();
  std::optional<TrajectoryFollower> follower_;
  int64_t trajectory_start_ns_ = 0;

  // Grasp.
  HybridForceVelocityController::Goal goal_;
  /// The grasp in execution's: the goal's object_distance_m, or the parameter's.
  double goal_object_distance_m_ = 0.03;
  HybridForceVelocityController::Output law_out_;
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
  std::vector<Output> outputs_;
};

/// "WAITING", "IDLE", ... as the message enum's names.
const char* ToString(ArmController::Phase phase);

}  // namespace ssg::control
