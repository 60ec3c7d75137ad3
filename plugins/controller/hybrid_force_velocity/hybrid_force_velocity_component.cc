#include "hybrid_force_velocity_component.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sensor_tool.h"
#include "ssg/arm/arm_error.h"
#include "ssg/arm/gripper_geometry.h"
#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"

namespace ssg::controller {
namespace {

using Law = control::HybridForceVelocityController;

constexpr const char* kFlangeLink = "iiwa_link_ee";

// ssg::arm's Jacobians are [ω; v] (Drake's order); ssg::control's are [v; ω].
Eigen::Matrix<double, 6, arm::kNumJoints> LinearFirst(const arm::Jacobian& J) {
  Eigen::Matrix<double, 6, arm::kNumJoints> out;
  out.topRows<3>() = J.bottomRows<3>();
  out.bottomRows<3>() = J.topRows<3>();
  return out;
}

using msgs::ToEigen;
using msgs::ToMsg;

Eigen::Vector3d Vector3Param(const ParameterSet& p, const std::string& name) {
  const auto& v = p.GetDoubleList(name);
  return {v[0], v[1], v[2]};
}

double Deg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace

HybridForceVelocityComponent::HybridForceVelocityComponent() {
  DeclareInput<ssg_msgs_JointState>(
      "joint_states", Qos::Sensor(),
      [this](const ssg_msgs_JointState& m, const SampleInfo&) { OnJointState(m); });
  DeclareInput<ssg_msgs_Wrench>(
      "wrench", Qos::Sensor(),
      [this](const ssg_msgs_Wrench& m, const SampleInfo&) { OnWrench(m); });
  DeclareOptionalInput<ssg_msgs_JointTrajectory>(
      "trajectory", Qos::Reliable(4),
      [this](const ssg_msgs_JointTrajectory& m, const SampleInfo&) { OnTrajectory(m); });
  DeclareOptionalInput<ssg_msgs_GraspConfiguration>(
      "grasp_goal", Qos::Reliable(4),
      [this](const ssg_msgs_GraspConfiguration& m, const SampleInfo&) { OnGoal(m); });
  DeclareOptionalInput<ssg_msgs_ControllerCommand>(
      "command", Qos::Reliable(16),
      [this](const ssg_msgs_ControllerCommand& m, const SampleInfo&) { OnCommand(m); });
  joint_command_ = &DeclareOutput<ssg_msgs_JointState>("joint_command", Qos::Reliable(1));
  external_wrench_ = &DeclareOutput<ssg_msgs_Wrench>("external_wrench", Qos::Sensor());
  status_ = &DeclareOutput<ssg_msgs_ControllerStatus>("controller_status", Qos::Reliable(32));
  close_gripper_ = &DeclareOutput<ssg_msgs_GripperCommand>("close_gripper", Qos::Reliable(10));

  // Timing.
  DeclareDouble("rate_hz", 1000.0, 10.0, 4000.0, "Hz", "control rate (the arm's servo rate)");
  DeclareDouble("status_rate_hz", 50.0, 0.1, 1000.0, "Hz",
                "rate of controller_status (phase changes are published at once)");
  // Model and frames.
  DeclareString("urdf_file", "", {}, "robot model; empty = the installed iiwa7_ssg.urdf");
  DeclareString("sensor_link", "ft_sensor", {},
                "URDF link whose frame is the F/T sensor frame S (rigidly below the flange)");
  DeclareString("base_frame_id", "base", {},
                "frame of the goal's vectors and the outputs' headers (the arm base)");
  DeclareBool("negate_wrench", false,
              "negate the raw reading (a source that reports the wrench ON the tool)");
  DeclareDouble("tool_mass_kg", -1.0, -1.0, 50.0, "kg",
                "mass below the sensor; < 0 = the URDF's links below sensor_link");
  DeclareParameter({"tool_com_m",
                    ParamType::kDoubleList,
                    std::vector<double>{0, 0, 0},
                    -1.0,
                    1.0,
                    {},
                    3,
                    "m",
                    "tool CoM in S (used when tool_mass_kg >= 0)"});
  DeclareParameter({"tool_inertia_kgm2",
                    ParamType::kDoubleList,
                    std::vector<double>{0, 0, 0, 0, 0, 0},
                    -10.0,
                    10.0,
                    {},
                    6,
                    "kg*m^2",
                    "tool inertia about its CoM in S axes: Ixx Iyy Izz Ixy Ixz Iyz (used when "
                    "tool_mass_kg >= 0)"});
  DeclareParameter({"gravity_mps2",
                    ParamType::kDoubleList,
                    std::vector<double>{0, 0, -9.81},
                    -20.0,
                    20.0,
                    {},
                    3,
                    "m/s^2",
                    "gravity in the base frame"});
  DeclareDouble("acceleration_filter_tau_s", 0.02, 0.0, 1.0, "s",
                "low-pass of q̈ (differentiated q̇) for the inertial compensation");
  // Table and goal.
  DeclareDouble("table_height_m", -0.02, -2.0, 2.0, "m",
                "table plane: the point (0, 0, table_height_m) of the base frame lies on it");
  DeclareParameter({"table_normal",
                    ParamType::kDoubleList,
                    std::vector<double>{0, 0, 1},
                    -1.0,
                    1.0,
                    {},
                    3,
                    "",
                    "table normal in the base frame, pointing up (normalised)"});
  DeclareDouble("object_distance_m", 0.03, 0.0, 1.0, "m",
                "x-y distance from the scoop tip to the object at the descent start (d of "
                "eq. 3.3.9; the pre-grasp of section 3.3.2 leaves 3 cm)");
  DeclareDouble("max_approach_misalignment_rad", 0.35, 0.0, M_PI, "rad",
                "refuse a goal whose approach axis is further than this from the hand's {H} y");
  // Hybrid force-velocity law (ssg::control, docs/control.md).
  const Law::Params l;
  DeclareDouble("schedule_h_unit_m", l.schedule.h_unit_m, 1e-4, 10.0, "m",
                "one unit of h in f = 2^h (Fig. 3.16): centimetres");
  DeclareDouble("schedule_h_saturation", l.schedule.h_saturation, 0.0, 10.0, "",
                "h (in units) above which f is constant (2.3: 4.92 N)");
  DeclareDouble("force_gain_mps_per_n", l.force_gain_mps_per_n, 1e-5, 1.0, "m/s/N",
                "k_f: normal speed per N of force error");
  DeclareDouble("max_normal_speed_mps", l.max_normal_speed_mps, 1e-4, 0.5, "m/s",
                "clamp of the normal speed");
  DeclareDouble("slide_force_n", l.slide_force_n, 0.05, 10.0, "N",
                "F_n kept against the table while sliding");
  DeclareDouble("slide_gain_mps_per_n", l.slide_gain_mps_per_n, 1e-5, 1.0, "m/s/N",
                "k_s: slide speed per N of normal force");
  DeclareDouble("max_slide_speed_mps", l.max_slide_speed_mps, 1e-4, 0.5, "m/s",
                "clamp of the slide speed");
  DeclareDouble("max_normal_accel_mps2", l.max_normal_accel_mps2, 1e-3, 10.0, "m/s^2",
                "ramp of the normal velocity");
  DeclareDouble("max_slide_accel_mps2", l.max_slide_accel_mps2, 1e-3, 10.0, "m/s^2",
                "ramp of the slide velocity");
  DeclareDouble("max_angular_accel_radps2", l.max_angular_accel_radps2, 1e-3, 50.0, "rad/s^2",
                "ramp of the tilt velocity");
  DeclareDouble("force_filter_tau_s", l.force_filter_tau_s, 0.0, 1.0, "s",
                "low-pass of the measured force");
  DeclareDouble("contact_on_n", l.contact_on_n, 0.01, 10.0, "N", "table contact: F_n above this");
  DeclareDouble("contact_off_n", l.contact_off_n, 0.0, 10.0, "N",
                "table contact released below this (<= contact_on_n)");
  DeclareDouble("contact_debounce_s", l.contact_debounce_s, 0.0, 1.0, "s",
                "time above/below the contact thresholds");
  DeclareDouble("object_force_n", l.object_force_n, 0.01, 10.0, "N",
                "object contact: rise of the force against the slide above its baseline");
  DeclareDouble("object_debounce_s", l.object_debounce_s, 0.0, 1.0, "s", "time the rise must last");
  DeclareDouble("vision_contact_overrun_m", l.vision_contact_overrun_m, 0.0, 0.3, "m",
                "> 0: the object also counts as met once the scoop tip is this far past "
                "object_distance_m (for objects too light to push back); 0 = force only");
  DeclareDouble("object_force_window_m", l.object_force_window_m, 0.0, 0.5, "m",
                "> 0: a force rise counts as the object only once the scoop tip is within "
                "this of the goal's object distance (the baseline follows the force before); "
                "0 = anywhere (the thesis)");
  DeclareDouble("object_blanking_s", l.object_blanking_s, 0.0, 10.0, "s",
                "no object detection this soon after the slide starts");
  DeclareDouble("baseline_tau_s", l.baseline_tau_s, 0.0, 10.0, "s",
                "low-pass tracking the sliding friction (object detection baseline)");
  DeclareDouble("post_contact_slide_s", l.post_contact_slide_s, 0.0, 30.0, "s",
                "slide after the object contact (section 3.3.3: 2 s)");
  DeclareBool("hold_height_after_contact", l.hold_height_after_contact,
              "true: after the object contact the hand keeps its height and slides at most "
              "at k_s slide_force_n, so that fingers pressing on the object's top do not "
              "lift it; false: the slide's force loop goes on (the thesis)");
  DeclareDouble("max_descent_time_s", l.max_descent_time_s, 0.1, 300.0, "s",
                "FAILED table_not_found after this long descending");
  DeclareDouble("max_slide_distance_m", l.max_slide_distance_m, 0.001, 2.0, "m",
                "FAILED object_not_found after sliding this far");
  DeclareDouble("tilt_gain", l.tilt_gain, 0.0, 10.0, "", "k_alpha of eq. 3.3.9 (1 = the thesis)");
  DeclareDouble("min_tilt_distance_m", l.min_tilt_distance_m, 1e-4, 1.0, "m",
                "floor of d in eq. 3.3.9");
  DeclareDouble("max_angular_speed_radps", l.max_angular_speed_radps, 1e-3, 5.0, "rad/s",
                "clamp of the tilt speed");
  // Bias.
  const control::BiasEstimator::Params b;
  DeclareDouble("bias_window_s", b.window_s, 0.01, 10.0, "s", "F/T bias averaging window at rest");
  DeclareDouble("bias_timeout_s", 3.0, 0.05, 60.0, "s",
                "FAILED bias_not_settled if no window at rest completes within this");
  DeclareDouble("bias_max_speed_mps", b.max_linear_speed_mps, 1e-6, 1.0, "m/s",
                "at rest: sensor origin slower than this (and 10x this in rad/s)");
  DeclareDouble("bias_max_force_spread_n", b.max_force_spread_n, 1e-3, 20.0, "N",
                "steady: spread of each force component over the window");
  DeclareDouble("bias_max_torque_spread_nm", b.max_torque_spread_nm, 1e-4, 5.0, "N*m",
                "steady: spread of each torque component over the window");
  // Safety.
  const control::SafetyMonitor::Params s;
  DeclareDouble("force_limit_n", s.force_limit_n, 0.1, 500.0, "N",
                "ABORTED force_limit above this |external force|");
  DeclareDouble("wrench_timeout_s", s.wrench_timeout_s, 1e-3, 10.0, "s",
                "ABORTED wrench_timeout after this long without a wrench");
  DeclareDouble("joint_state_timeout_s", s.joint_state_timeout_s, 1e-3, 10.0, "s",
                "ABORTED joint_state_timeout after this long without a joint state");
  // Differential kinematics.
  const control::DampedLeastSquares::Params d;
  DeclareDouble("dls_lambda_max", d.lambda_max, 0.0, 1.0, "",
                "damping of the least squares at a singularity");
  DeclareDouble("dls_epsilon", d.epsilon, 1e-4, 1.0, "",
                "smallest singular value below which the damping starts");
  DeclareDouble("joint_limit_margin_rad", d.position_margin_rad, 0.0, 0.5, "rad",
                "a joint stops this far inside its position limits in Cartesian control");
  DeclareDouble("cartesian_velocity_scale", 0.5, 0.01, 1.0, "",
                "share of the joint velocity limits allowed in Cartesian control");
  // Trajectories.
  DeclareDouble("trajectory_start_tolerance_rad", 0.05, 0.0, 1.0, "rad",
                "a trajectory starting at t = 0 must start this close to the commanded position");
  DeclareDouble("trajectory_blend_s", 0.2, 0.0, 5.0, "s",
                "the start offset of a trajectory is blended out over this");
  DeclareDouble("trajectory_velocity_tolerance", 0.05, 0.0, 1.0, "",
                "relative slack on the joint velocity limits for trajectories");
  DeclareDouble("max_trajectory_delay_s", 2.0, 0.0, 60.0, "s",
                "refuse a trajectory stamped further in the future than this");
}

HybridForceVelocityComponent::~HybridForceVelocityComponent() = default;

void HybridForceVelocityComponent::OnConfigure() {
  const auto& p = parameters();
  const std::string urdf_param = p.GetString("urdf_file");
  const std::string urdf = urdf_param.empty() ? arm::RobotModel::DefaultUrdfPath() : urdf_param;
  model_ = std::make_unique<arm::RobotModel>(arm::RobotModel::FromUrdfFile(urdf));
  joint_names_.clear();
  for (const auto& j : model_->joints()) joint_names_.push_back(j.name);
  joint_name_ptrs_.clear();
  for (auto& n : joint_names_) joint_name_ptrs_.push_back(n.data());

  SensorTool sensor;
  try {
    sensor = ReadSensorToolFile(urdf, kFlangeLink, p.GetString("sensor_link"));
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) + " (parameters urdf_file, sensor_link)");
  }
  X_7_sensor_ = model_->X_7_flange() * sensor.X_flange_sensor;
  control::ToolInertia tool = sensor.tool;
  if (p.GetDouble("tool_mass_kg") >= 0) {
    tool.mass_kg = p.GetDouble("tool_mass_kg");
    tool.p_S_com_m = Vector3Param(p, "tool_com_m");
    const auto& I = p.GetDoubleList("tool_inertia_kgm2");
    tool.I_com_S_kgm2 << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  }
  compensator_ =
      std::make_unique<control::WrenchCompensator>(tool, Vector3Param(p, "gravity_mps2"));
  negate_wrench_ = p.GetBool("negate_wrench");
  acceleration_tau_s_ = p.GetDouble("acceleration_filter_tau_s");

  // The underside of the scoop plate (ssg::arm::GripperShapes, the planner's geometry):
  // its lowest corner is what meets the table, whatever the tilt.
  scoop_corners_H_.clear();
  for (const arm::Shape& shape : arm::GripperShapes()) {
    if (shape.name != "gripper_scoop") continue;
    const Eigen::Vector3d h = shape.size_m / 2;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        scoop_corners_H_.push_back(shape.X_body_shape *
                                   Eigen::Vector3d(sx * h.x(), sy * h.y(), -h.z()));
  }
  if (scoop_corners_H_.empty())
    throw std::logic_error("ssg::arm::GripperShapes() has no gripper_scoop shape");

  base_frame_id_ = p.GetString("base_frame_id");
  table_normal_ = Vector3Param(p, "table_normal");
  if (table_normal_.norm() < 1e-6) throw ParameterError("parameter 'table_normal' is zero");
  table_normal_.normalize();
  table_offset_m_ = table_normal_.dot(Eigen::Vector3d(0, 0, p.GetDouble("table_height_m")));
  object_distance_m_ = p.GetDouble("object_distance_m");
  max_misalignment_rad_ = p.GetDouble("max_approach_misalignment_rad");

  Law::Params& lp = law_params_;
  lp.schedule.h_unit_m = p.GetDouble("schedule_h_unit_m");
  lp.schedule.h_saturation = p.GetDouble("schedule_h_saturation");
  lp.force_gain_mps_per_n = p.GetDouble("force_gain_mps_per_n");
  lp.max_normal_speed_mps = p.GetDouble("max_normal_speed_mps");
  lp.slide_force_n = p.GetDouble("slide_force_n");
  lp.slide_gain_mps_per_n = p.GetDouble("slide_gain_mps_per_n");
  lp.max_slide_speed_mps = p.GetDouble("max_slide_speed_mps");
  lp.max_normal_accel_mps2 = p.GetDouble("max_normal_accel_mps2");
  lp.max_slide_accel_mps2 = p.GetDouble("max_slide_accel_mps2");
  lp.max_angular_accel_radps2 = p.GetDouble("max_angular_accel_radps2");
  lp.force_filter_tau_s = p.GetDouble("force_filter_tau_s");
  lp.contact_on_n = p.GetDouble("contact_on_n");
  lp.contact_off_n = p.GetDouble("contact_off_n");
  lp.contact_debounce_s = p.GetDouble("contact_debounce_s");
  lp.object_force_n = p.GetDouble("object_force_n");
  lp.object_debounce_s = p.GetDouble("object_debounce_s");
  lp.vision_contact_overrun_m = p.GetDouble("vision_contact_overrun_m");
  lp.object_force_window_m = p.GetDouble("object_force_window_m");
  lp.object_blanking_s = p.GetDouble("object_blanking_s");
  lp.baseline_tau_s = p.GetDouble("baseline_tau_s");
  lp.post_contact_slide_s = p.GetDouble("post_contact_slide_s");
  lp.hold_height_after_contact = p.GetBool("hold_height_after_contact");
  lp.max_descent_time_s = p.GetDouble("max_descent_time_s");
  lp.max_slide_distance_m = p.GetDouble("max_slide_distance_m");
  lp.tilt_gain = p.GetDouble("tilt_gain");
  lp.min_tilt_distance_m = p.GetDouble("min_tilt_distance_m");
  lp.max_angular_speed_radps = p.GetDouble("max_angular_speed_radps");
  try {
    law_ = std::make_unique<Law>(lp);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) +
                         " (parameters contact_on_n = " + std::to_string(lp.contact_on_n) +
                         ", contact_off_n = " + std::to_string(lp.contact_off_n) + ")");
  }

  control::BiasEstimator::Params bp;
  bp.window_s = p.GetDouble("bias_window_s");
  bp.max_linear_speed_mps = p.GetDouble("bias_max_speed_mps");
  bp.max_angular_speed_radps = 10 * bp.max_linear_speed_mps;
  bp.max_force_spread_n = p.GetDouble("bias_max_force_spread_n");
  bp.max_torque_spread_nm = p.GetDouble("bias_max_torque_spread_nm");
  bias_ = std::make_unique<control::BiasEstimator>(bp);
  bias_timeout_s_ = p.GetDouble("bias_timeout_s");
  if (bias_timeout_s_ < bp.window_s)
    throw ParameterError("parameter 'bias_timeout_s' = " + std::to_string(bias_timeout_s_) +
                         " s is shorter than 'bias_window_s' = " + std::to_string(bp.window_s) +
                         " s: no bias could ever be taken");

  control::SafetyMonitor::Params sp;
  sp.force_limit_n = p.GetDouble("force_limit_n");
  sp.wrench_timeout_s = p.GetDouble("wrench_timeout_s");
  sp.joint_state_timeout_s = p.GetDouble("joint_state_timeout_s");
  sp.q_min_rad = model_->lower_limits();
  sp.q_max_rad = model_->upper_limits();
  monitor_ = std::make_unique<control::SafetyMonitor>(sp);

  control::DampedLeastSquares::Params dp;
  dp.lambda_max = p.GetDouble("dls_lambda_max");
  dp.epsilon = p.GetDouble("dls_epsilon");
  dp.position_margin_rad = p.GetDouble("joint_limit_margin_rad");
  dls_ = std::make_unique<control::DampedLeastSquares>(
      dp, control::DampedLeastSquares::Limits{
              model_->lower_limits(), model_->upper_limits(),
              model_->velocity_limits() * p.GetDouble("cartesian_velocity_scale")});

  trajectory_limits_.lower_rad = model_->lower_limits();
  trajectory_limits_.upper_rad = model_->upper_limits();
  trajectory_limits_.velocity_radps = model_->velocity_limits();
  trajectory_limits_.start_tolerance_rad = p.GetDouble("trajectory_start_tolerance_rad");
  trajectory_limits_.velocity_tolerance = p.GetDouble("trajectory_velocity_tolerance");
  trajectory_limits_.blend_s = p.GetDouble("trajectory_blend_s");
  max_trajectory_delay_s_ = p.GetDouble("max_trajectory_delay_s");

  period_s_ = 1.0 / p.GetDouble("rate_hz");
  status_period_s_ = 1.0 / p.GetDouble("status_rate_hz");
  DeclarePeriodic("control", p.GetDouble("rate_hz"), [this] { Tick(); });
  Info("sensor frame S = '{}', tool below it: {} ({:.3f} kg, CoM {:.4f} {:.4f} {:.4f} m in S)",
       p.GetString("sensor_link"), fmt::join(sensor.links, ", "), tool.mass_kg, tool.p_S_com_m.x(),
       tool.p_S_com_m.y(), tool.p_S_com_m.z());
}

void HybridForceVelocityComponent::OnActivate() {
  phase_ = Phase::kWaiting;
  have_q_ = have_wrench_ = have_command_ = false;
  last_tick_ns_ = -1;
  next_status_ns_ = 0;
  detail_ = "waiting for joint_states and wrench";
}

// --- Inputs ---------------------------------------------------------------------

void HybridForceVelocityComponent::OnJointState(const ssg_msgs_JointState& msg) {
  const uint32_t n = msg.position_rad._buffer ? msg.position_rad._length : 0;
  if (n != arm::kNumJoints) {
    Abort("bad_joint_state",
          fmt::format("joint_states has {} positions; the arm has {} joints ({})", n,
                      arm::kNumJoints, fmt::join(joint_names_, ", ")));
    return;
  }
  // Joint order: the names when given (any order), else the model's order.
  std::array<int, arm::kNumJoints> index;
  for (int i = 0; i < arm::kNumJoints; ++i) index[i] = i;
  const uint32_t names = msg.name._buffer ? msg.name._length : 0;
  if (names != 0) {
    if (names != arm::kNumJoints) {
      Abort("bad_joint_state", fmt::format("joint_states has {} names for {} positions", names, n));
      return;
    }
    for (int i = 0; i < arm::kNumJoints; ++i) {
      const char* name = msg.name._buffer[i] ? msg.name._buffer[i] : "";
      const auto it = std::find(joint_names_.begin(), joint_names_.end(), name);
      if (it == joint_names_.end()) {
        Abort("bad_joint_state", fmt::format("joint_states names an unknown joint '{}' (known: {})",
                                             name, fmt::join(joint_names_, ", ")));
        return;
      }
      index[i] = static_cast<int>(it - joint_names_.begin());
    }
  }
  arm::JointVector q, qd;
  for (int i = 0; i < arm::kNumJoints; ++i) q[index[i]] = msg.position_rad._buffer[i];
  if (!q.allFinite()) {
    Abort("bad_joint_state", fmt::format("joint_states position_rad is not finite: [{}]",
                                         fmt::join(q.data(), q.data() + q.size(), ", ")));
    return;
  }
  const uint32_t nv = msg.velocity_radps._buffer ? msg.velocity_radps._length : 0;
  if (nv != 0 && nv != arm::kNumJoints) {
    Abort("bad_joint_state",
          fmt::format("joint_states has {} velocities for {} positions", nv, arm::kNumJoints));
    return;
  }
  const int64_t stamp = msg.header.stamp_ns;
  const double dt = last_joint_stamp_ns_ >= 0 && stamp > last_joint_stamp_ns_
                        ? (stamp - last_joint_stamp_ns_) * 1e-9
                        : 0.0;
  if (nv == arm::kNumJoints) {
    for (int i = 0; i < arm::kNumJoints; ++i) qd[index[i]] = msg.velocity_radps._buffer[i];
    if (!qd.allFinite()) {
      Abort("bad_joint_state", fmt::format("joint_states velocity_radps is not finite: [{}]",
                                           fmt::join(qd.data(), qd.data() + qd.size(), ", ")));
      return;
    }
  } else {
    qd = have_q_ && dt > 0 ? arm::JointVector((q - q_meas_) / dt) : qd_meas_;
  }
  if (have_q_ && dt > 0) {
    const double a = acceleration_tau_s_ > 0 ? 1.0 - std::exp(-dt / acceleration_tau_s_) : 1.0;
    qdd_meas_ += a * (arm::JointVector((qd - qd_meas_) / dt) - qdd_meas_);
  }
  if (dt > 0 || last_joint_stamp_ns_ < 0) last_joint_stamp_ns_ = stamp;
  q_meas_ = q;
  qd_meas_ = qd;
  have_q_ = true;
  monitor_->OnJointState();
}

void HybridForceVelocityComponent::OnWrench(const ssg_msgs_Wrench& msg) {
  control::Wrench6 w;
  w << msg.force_n.x, msg.force_n.y, msg.force_n.z, msg.torque_nm.x, msg.torque_nm.y,
      msg.torque_nm.z;
  if (!w.allFinite()) {
    Abort("bad_wrench", fmt::format("wrench is not finite: force [{}, {}, {}] N, torque [{}, {}, "
                                    "{}] N*m",
                                    w[0], w[1], w[2], w[3], w[4], w[5]));
    return;
  }
  raw_wrench_S_ = negate_wrench_ ? control::Wrench6(-w) : w;
  have_wrench_ = true;
  monitor_->OnWrench();
}

bool HybridForceVelocityComponent::AcceptsCommands(int64_t stamp_ns, const char* what) {
  if (phase_ == Phase::kWaiting) {
    Reject(stamp_ns, "not_ready",
           fmt::format("{} before the first joint state and wrench: nothing to start from", what));
    return false;
  }
  if (phase_ == Phase::kAborted) {
    Reject(stamp_ns, "aborted",
           fmt::format("{} while ABORTED ({}): send a RESET command first", what, reason_));
    return false;
  }
  return true;
}

void HybridForceVelocityComponent::OnTrajectory(const ssg_msgs_JointTrajectory& msg) {
  const int64_t stamp = msg.header.stamp_ns;
  if (!AcceptsCommands(stamp, "trajectory")) return;
  std::array<int, arm::kNumJoints> index;
  for (int i = 0; i < arm::kNumJoints; ++i) index[i] = i;
  const uint32_t names = msg.joint_names._buffer ? msg.joint_names._length : 0;
  if (names != 0) {
    if (names != arm::kNumJoints) {
      Reject(stamp, "bad_trajectory",
             fmt::format("{} joint names; the arm has {} joints ({})", names, arm::kNumJoints,
                         fmt::join(joint_names_, ", ")));
      return;
    }
    for (int i = 0; i < arm::kNumJoints; ++i) {
      const char* name = msg.joint_names._buffer[i] ? msg.joint_names._buffer[i] : "";
      const auto it = std::find(joint_names_.begin(), joint_names_.end(), name);
      if (it == joint_names_.end()) {
        Reject(stamp, "bad_trajectory",
               fmt::format("unknown joint '{}' (known: {})", name, fmt::join(joint_names_, ", ")));
        return;
      }
      index[i] = static_cast<int>(it - joint_names_.begin());
    }
  }
  const uint32_t count = msg.points._buffer ? msg.points._length : 0;
  std::vector<TrajectoryFollower::Point> points(count);
  bool velocities = count > 0;
  for (uint32_t k = 0; k < count; ++k) {
    const ssg_msgs_JointTrajectoryPoint& m = msg.points._buffer[k];
    const uint32_t np = m.position_rad._buffer ? m.position_rad._length : 0;
    const uint32_t nv = m.velocity_radps._buffer ? m.velocity_radps._length : 0;
    if (np != arm::kNumJoints || (nv != 0 && nv != arm::kNumJoints)) {
      Reject(stamp, "bad_trajectory",
             fmt::format("point {} has {} positions and {} velocities; the arm has {} joints", k,
                         np, nv, arm::kNumJoints));
      return;
    }
    points[k].time_s = m.time_from_start_ns * 1e-9;
    for (int i = 0; i < arm::kNumJoints; ++i) {
      points[k].q_rad[index[i]] = m.position_rad._buffer[i];
      points[k].qd_radps[index[i]] = nv ? m.velocity_radps._buffer[i] : 0.0;
    }
    velocities = velocities && nv == arm::kNumJoints;
  }
  const int64_t now = NowNs();
  if ((stamp - now) * 1e-9 > max_trajectory_delay_s_) {
    Reject(stamp, "bad_trajectory",
           fmt::format("stamped {:.3f} s in the future (max_trajectory_delay_s = {} s): a clock "
                       "of another source?",
                       (stamp - now) * 1e-9, max_trajectory_delay_s_));
    return;
  }
  try {
    follower_.emplace(std::move(points), velocities, q_cmd_, trajectory_limits_);
  } catch (const std::invalid_argument& e) {
    follower_.reset();
    if (phase_ == Phase::kTrajectory)
      Enter(Phase::kHold,
            "the trajectory in execution was "
            "replaced by a refused one: holding");
    Reject(stamp, "bad_trajectory", e.what());
    return;
  }
  trajectory_start_ns_ = std::max(now, stamp);
  command_stamp_ns_ = stamp;
  law_active_ = false;
  qd_cmd_.setZero();
  Enter(Phase::kTrajectory,
        fmt::format("{} points over {:.3f} s", follower_->size(), follower_->duration_s()));
}

void HybridForceVelocityComponent::OnGoal(const ssg_msgs_GraspConfiguration& msg) {
  const int64_t stamp = msg.header.stamp_ns;
  if (!AcceptsCommands(stamp, "grasp goal")) return;
  const std::string frame = msg.header.frame_id ? msg.header.frame_id : "";
  if (!frame.empty() && frame != base_frame_id_) {
    Reject(stamp, "bad_goal",
           fmt::format("approach_axis is in frame '{}'; the controller works in '{}' "
                       "(parameter base_frame_id)",
                       frame, base_frame_id_));
    return;
  }
  const Eigen::Vector3d a = ToEigen(msg.approach_axis);
  const double alpha = msg.alignment_angle_rad;
  if (!a.allFinite() || !std::isfinite(alpha) || std::abs(alpha) > M_PI / 2 + 1e-9) {
    Reject(stamp, "bad_goal",
           fmt::format("approach_axis [{}, {}, {}] and alignment_angle_rad {} must be finite, "
                       "|alpha| <= pi/2",
                       a.x(), a.y(), a.z(), alpha));
    return;
  }
  if (msg.has_object_distance &&
      !(std::isfinite(msg.object_distance_m) && msg.object_distance_m >= 0)) {
    Reject(stamp, "bad_goal",
           fmt::format("object_distance_m {} (the scoop edge to the object's near face) must "
                       "be finite and >= 0",
                       msg.object_distance_m));
    return;
  }
  const Eigen::Vector3d& n = table_normal_;
  const Eigen::Vector3d a_plane = a - a.dot(n) * n;
  if (a_plane.norm() < 1e-3) {
    Reject(stamp, "bad_goal",
           fmt::format("approach_axis [{}, {}, {}] is zero or along the table normal", a.x(), a.y(),
                       a.z()));
    return;
  }
  const Eigen::Vector3d a_unit = a_plane.normalized();
  const Eigen::Vector3d y_H = model_->CalcHandPose(q_meas_).linear().col(1);
  const Eigen::Vector3d y_plane = y_H - y_H.dot(n) * n;
  const double misalignment =
      y_plane.norm() < 1e-6 ? M_PI / 2
                            : std::acos(std::clamp(y_plane.normalized().dot(a_unit), -1.0, 1.0));
  if (misalignment > max_misalignment_rad_) {
    Reject(stamp, "bad_goal",
           fmt::format("the hand's approach axis ({{H}} y) is {:.1f} deg from the goal's in the "
                       "table plane (at most {:.1f} deg, max_approach_misalignment_rad): is the "
                       "arm at the pre-grasp pose?",
                       Deg(misalignment), Deg(max_misalignment_rad_)));
    return;
  }
  goal_.n_B = n;
  goal_.approach_B = a_unit;
  goal_.tilt_axis_B = a_unit.cross(n).normalized();  // {H} x at the grasp (Fig. 3.17)
  goal_.alpha_target_rad = alpha;
  goal_object_distance_m_ = msg.has_object_distance ? msg.object_distance_m : object_distance_m_;
  command_stamp_ns_ = stamp;
  follower_.reset();
  law_active_ = false;
  close_sent_ = false;
  law_out_ = Law::Output{};
  qd_cmd_.setZero();
  bias_->Reset();
  Enter(Phase::kBias,
        fmt::format("grasp goal {} (object {}): approach [{:.3f}, {:.3f}, {:.3f}], alpha {:.3f} "
                    "rad, object {:.4f} m ahead ({}); taking the F/T bias at rest",
                    msg.name ? msg.name : "", msg.object_id, a_unit.x(), a_unit.y(), a_unit.z(),
                    alpha, goal_object_distance_m_,
                    msg.has_object_distance ? "the goal's" : "object_distance_m"));
}

void HybridForceVelocityComponent::OnCommand(const ssg_msgs_ControllerCommand& msg) {
  const std::string why = msg.reason ? msg.reason : "";
  switch (msg.command) {
    case ssg_msgs_CONTROLLER_CMD_ABORT:
      Abort("abort_requested", why.empty() ? "ABORT command" : "ABORT command: " + why);
      return;
    case ssg_msgs_CONTROLLER_CMD_HOLD:
      if (phase_ == Phase::kWaiting || phase_ == Phase::kAborted) {
        Reject(msg.header.stamp_ns, phase_ == Phase::kWaiting ? "not_ready" : "aborted",
               fmt::format("HOLD in {}: nothing moves",
                           phase_ == Phase::kWaiting ? "WAITING" : "ABORTED"));
        return;
      }
      follower_.reset();
      law_active_ = false;
      qd_cmd_.setZero();
      Enter(Phase::kHold, why.empty() ? "HOLD command" : "HOLD command: " + why);
      return;
    case ssg_msgs_CONTROLLER_CMD_RESET: {
      if (phase_ == Phase::kWaiting || !have_q_ || !have_wrench_) {
        Reject(msg.header.stamp_ns, "not_ready", "RESET before the first joint state and wrench");
        return;
      }
      const double tw = monitor_->wrench_age_s(), tj = monitor_->joint_state_age_s();
      if (tw > parameters().GetDouble("wrench_timeout_s") ||
          tj > parameters().GetDouble("joint_state_timeout_s")) {
        Reject(msg.header.stamp_ns, "not_ready",
               fmt::format("RESET refused: last wrench {:.3f} s ago, last joint state {:.3f} s ago",
                           tw, tj));
        return;
      }
      if (phase_ == Phase::kTrajectory ||
          (law_active_ && phase_ != Phase::kFailed && phase_ != Phase::kDone)) {
        Reject(msg.header.stamp_ns, "busy", "RESET while moving: send HOLD first");
        return;
      }
      monitor_->Reset();
      follower_.reset();
      law_active_ = false;
      q_cmd_ = q_meas_;
      qd_cmd_.setZero();
      have_command_ = true;
      reason_.clear();
      Enter(Phase::kIdle, why.empty() ? "RESET: holding the measured position"
                                      : "RESET (" + why + "): holding the measured position");
      return;
    }
  }
  Warn("ignoring command with unknown value {} (known: 0 HOLD, 1 ABORT, 2 RESET)",
       static_cast<int>(msg.command));
}

// --- The control period ------------------------------------------------------------

HybridForceVelocityComponent::Kinematics HybridForceVelocityComponent::ComputeKinematics() const {
  Kinematics k;
  arm::BodyPoses X;
  model_->CalcBodyPoses(q_meas_, &X);
  k.X_B_S = X[arm::kNumJoints] * X_7_sensor_;
  k.X_B_H = X[arm::kNumJoints] * model_->X_7_hand();
  k.J_S = LinearFirst(model_->CalcJacobian(q_meas_, X_7_sensor_));
  // J̇ q̇ as the directional derivative of J along q̇ (one more Jacobian).
  const double qd_norm = qd_meas_.norm();
  if (qd_norm > 1e-12) {
    const double eps = 1e-6 / qd_norm;
    const arm::JointVector q2 = q_meas_ + eps * qd_meas_;
    k.Jdot_S = (LinearFirst(model_->CalcJacobian(q2, X_7_sensor_)) - k.J_S) / eps;
  } else {
    k.Jdot_S.setZero();
  }
  return k;
}

double HybridForceVelocityComponent::HeightAboveTable(const Eigen::Isometry3d& X_B_H) const {
  double h = std::numeric_limits<double>::infinity();
  for (const auto& c : scoop_corners_H_) h = std::min(h, table_normal_.dot(X_B_H * c));
  return h - table_offset_m_;
}

double HybridForceVelocityComponent::MeasuredAlpha(const Eigen::Isometry3d& X_B_H) const {
  // The rotation about the tilt axis that takes the table normal to the hand's {H} z
  // (the hand is flat, {H} z = n, at the pre-grasp pose).
  const Eigen::Vector3d z = X_B_H.linear().col(2);
  const Eigen::Vector3d& t = goal_.tilt_axis_B;
  return std::atan2(t.dot(goal_.n_B.cross(z)), goal_.n_B.dot(z));
}

void HybridForceVelocityComponent::Tick() {
  const int64_t now = NowNs();
  if (phase_ == Phase::kWaiting) {
    if (have_q_ && have_wrench_) {
      q_cmd_ = q_meas_;
      qd_cmd_.setZero();
      have_command_ = true;
      monitor_->Reset();
      last_tick_ns_ = now;
      Enter(Phase::kIdle, "joint states and wrench arriving: holding the measured position");
    } else {
      detail_ = fmt::format("waiting for {}{}{}", have_q_ ? "" : "joint_states",
                            !have_q_ && !have_wrench_ ? " and " : "", have_wrench_ ? "" : "wrench");
      if (now >= next_status_ns_) PublishStatus();
    }
    return;
  }
  if (last_tick_ns_ < 0) {  // aborted before the streams started: nothing to integrate yet
    last_tick_ns_ = now;
    return;
  }
  // On the simulation clock a late period is run several times at the same time; the
  // first run takes the whole step.
  const double dt_s = (now - last_tick_ns_) * 1e-9;
  if (dt_s <= 0) return;
  last_tick_ns_ = now;
  phase_time_s_ += dt_s;
  // A stalled process must not integrate a huge step; the watchdogs see the full one.
  const double dt_ctrl = std::min(dt_s, 10 * period_s_);

  const Kinematics k = ComputeKinematics();
  const control::SensorMotion motion =
      control::SensorMotion::FromJacobian(k.J_S, k.Jdot_S, qd_meas_, qdd_meas_);
  const Eigen::Matrix3d& R = k.X_B_S.linear();
  const control::Wrench6 f_ext_S = compensator_->ExternalWrench(raw_wrench_S_, R, motion);
  control::Wrench6 f_ext_B;
  f_ext_B << R * f_ext_S.head<3>(), R * f_ext_S.tail<3>();

  const control::AbortReason trip = monitor_->Step(dt_s, f_ext_B.head<3>(), q_meas_);
  if (trip != control::AbortReason::kNone && phase_ != Phase::kAborted) {
    std::string detail;
    switch (trip) {
      case control::AbortReason::kWrenchTimeout:
        detail = fmt::format("no wrench for {:.3f} s (wrench_timeout_s = {} s)",
                             monitor_->wrench_age_s(), parameters().GetDouble("wrench_timeout_s"));
        break;
      case control::AbortReason::kJointStateTimeout:
        detail = fmt::format("no joint state for {:.3f} s (joint_state_timeout_s = {} s)",
                             monitor_->joint_state_age_s(),
                             parameters().GetDouble("joint_state_timeout_s"));
        break;
      case control::AbortReason::kForceLimit:
        detail = fmt::format("external force {:.2f} N above force_limit_n = {} N",
                             f_ext_B.head<3>().norm(), parameters().GetDouble("force_limit_n"));
        break;
      case control::AbortReason::kJointLimit: {
        const int j = monitor_->breached_joint();
        detail = fmt::format("joint {} at {:.4f} rad, outside [{:.4f}, {:.4f}]", j + 1, q_meas_[j],
                             model_->lower_limits()[j], model_->upper_limits()[j]);
        break;
      }
      case control::AbortReason::kNone:
        break;
    }
    Abort(control::ToString(trip), detail);
  }

  switch (phase_) {
    case Phase::kWaiting:
    case Phase::kIdle:
    case Phase::kHold:
    case Phase::kAborted:
      qd_cmd_.setZero();
      break;
    case Phase::kTrajectory: {
      const double t = (now - trajectory_start_ns_) * 1e-9;
      if (t < 0) {
        qd_cmd_.setZero();
        break;
      }
      const TrajectoryFollower::Sample s = follower_->At(t);
      q_cmd_ = s.q_rad;
      qd_cmd_ = s.qd_radps;
      if (s.done) {
        qd_cmd_.setZero();
        Enter(Phase::kHold,
              fmt::format("trajectory done after {:.3f} s: holding its last point (tracking error "
                          "{:.5f} rad)",
                          t, (q_cmd_ - q_meas_).cwiseAbs().maxCoeff()));
      }
      break;
    }
    case Phase::kBias: {
      qd_cmd_.setZero();
      const control::Wrench6 residual = raw_wrench_S_ - compensator_->InertialWrench(R, motion);
      const Eigen::Matrix<double, 6, 1> v = k.J_S * qd_meas_;
      if (bias_->Add(dt_s, residual, v.head<3>(), v.tail<3>())) {
        compensator_->set_bias(bias_->bias());
        law_->Start(goal_);
        law_active_ = true;
        p_H_descent_start_ = k.X_B_H.translation();
        Enter(Phase::kDescend,
              fmt::format("bias [{:.3f}, {:.3f}, {:.3f}] N, [{:.4f}, {:.4f}, {:.4f}] N*m; "
                          "descending from {:.4f} m above the table",
                          bias_->bias()[0], bias_->bias()[1], bias_->bias()[2], bias_->bias()[3],
                          bias_->bias()[4], bias_->bias()[5], HeightAboveTable(k.X_B_H)));
      } else if (phase_time_s_ > bias_timeout_s_) {
        Fail("bias_not_settled",
             fmt::format("no {:.2f} s at rest with a steady wrench within bias_timeout_s = {} s",
                         parameters().GetDouble("bias_window_s"), bias_timeout_s_));
      }
      break;
    }
    case Phase::kDescend:
    case Phase::kSlide:
    case Phase::kPostContactSlide:
    case Phase::kDone:
    case Phase::kFailed:
      if (law_active_) {
        StepGrasp(dt_ctrl, k, f_ext_B);
      } else {
        qd_cmd_.setZero();
      }
      break;
  }
  PublishJointCommand();
  PublishExternalWrench(f_ext_B);
  if (now >= next_status_ns_) PublishStatus();
}

void HybridForceVelocityComponent::StepGrasp(double dt_s, const Kinematics& k,
                                             const control::Wrench6& f_ext_B) {
  Law::Input in;
  in.f_ext_B_n = f_ext_B.head<3>();
  height_m_ = HeightAboveTable(k.X_B_H);
  alpha_rad_ = MeasuredAlpha(k.X_B_H);
  in.height_m = height_m_;
  in.alpha_rad = alpha_rad_;
  const double progress = (k.X_B_H.translation() - p_H_descent_start_).dot(goal_.approach_B);
  in.distance_to_go_m = goal_object_distance_m_ - progress;
  const Law::Phase before = law_->phase();
  law_out_ = law_->Step(dt_s, in);

  // The commanded twist is of {H}'s origin (the scoop hinge): the tilt turns the hand
  // about the hinge line. Integrated on the commanded joints, so that the commanded
  // Cartesian motion is exact and the servo's lag does not feed back into it.
  const Eigen::Matrix<double, 6, arm::kNumJoints> J_H =
      LinearFirst(model_->CalcJacobian(q_cmd_, model_->X_7_hand()));
  const control::DampedLeastSquares::Result r = dls_->Solve(J_H, law_out_.twist_B, q_cmd_, dt_s);
  qd_cmd_ = r.qdot_radps;
  q_cmd_ += qd_cmd_ * dt_s;

  if (law_out_.close_gripper && !close_sent_) {
    ssg_msgs_GripperCommand c{};
    dds::Borrow(c.header.frame_id, frame_empty_);
    c.command = ssg_msgs_GRIPPER_CLOSE;
    close_gripper_->Publish(c);
    close_sent_ = true;
    Info("object contact after {:.4f} m of slide{}: GRIPPER_CLOSE sent", law_->slide_distance_m(),
         law_->object_met_by_distance() ? " (by distance: the scoop is under the detected box)"
                                        : "");
  }
  const Law::Phase after = law_->phase();
  if (after != before) {
    switch (after) {
      case Law::Phase::kSlide:
        Enter(Phase::kSlide, fmt::format("table contact at {:.4f} m, F_n {:.3f} N: sliding",
                                         height_m_, law_out_.normal_force_n));
        break;
      case Law::Phase::kPostContactSlide:
        Enter(Phase::kPostContactSlide,
              fmt::format("object contact after {:.4f} m of slide: closing the gripper, sliding "
                          "{} s more",
                          law_->slide_distance_m(), law_params_.post_contact_slide_s));
        break;
      case Law::Phase::kDone:  // reported once the ramp to rest is over (below)
        break;
      case Law::Phase::kFailed:
        Fail(ToString(law_->failure()),
             law_->failure() == Law::Failure::kTableNotFound
                 ? fmt::format("no table contact within {} s (height {:.4f} m)",
                               law_params_.max_descent_time_s, height_m_)
                 : fmt::format("no object within {} m of slide", law_params_.max_slide_distance_m));
        law_active_ = true;  // ramp down
        break;
      default:
        break;
    }
  }
  // DONE and FAILED ramp the twist to zero; then the arm holds. DONE is reported at
  // rest, so that a lift trajectory sent on it starts from standstill.
  if ((after == Law::Phase::kDone || after == Law::Phase::kFailed) &&
      law_out_.twist_B.norm() == 0.0) {
    law_active_ = false;
    qd_cmd_.setZero();
    if (after == Law::Phase::kDone)
      Enter(Phase::kDone, fmt::format("grasp motion done and at rest: slid {:.4f} m, alpha {:.3f} "
                                      "rad",
                                      law_->slide_distance_m(), alpha_rad_));
  }
}

// --- Phases and outputs --------------------------------------------------------------

ssg_msgs_ControllerPhase HybridForceVelocityComponent::PhaseToMsg(Phase phase) {
  switch (phase) {
    case Phase::kWaiting:
      return ssg_msgs_CONTROLLER_WAITING;
    case Phase::kIdle:
      return ssg_msgs_CONTROLLER_IDLE;
    case Phase::kTrajectory:
      return ssg_msgs_CONTROLLER_TRAJECTORY;
    case Phase::kHold:
      return ssg_msgs_CONTROLLER_HOLD;
    case Phase::kBias:
      return ssg_msgs_CONTROLLER_BIAS;
    case Phase::kDescend:
      return ssg_msgs_CONTROLLER_DESCEND;
    case Phase::kSlide:
      return ssg_msgs_CONTROLLER_SLIDE;
    case Phase::kPostContactSlide:
      return ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE;
    case Phase::kDone:
      return ssg_msgs_CONTROLLER_DONE;
    case Phase::kFailed:
      return ssg_msgs_CONTROLLER_FAILED;
    case Phase::kAborted:
      return ssg_msgs_CONTROLLER_ABORTED;
  }
  return ssg_msgs_CONTROLLER_ABORTED;
}

void HybridForceVelocityComponent::Enter(Phase phase, const std::string& detail) {
  if (phase != phase_)
    Info("{} -> {}: {}", msgs::ToString(PhaseToMsg(phase_)), msgs::ToString(PhaseToMsg(phase)),
         detail);
  phase_ = phase;
  phase_time_s_ = 0;
  detail_ = detail;
  if (phase != Phase::kFailed && phase != Phase::kAborted) reason_.clear();
  next_status_ns_ = 0;  // publish now
  PublishStatus();
}

void HybridForceVelocityComponent::Abort(const std::string& reason, const std::string& detail) {
  if (phase_ == Phase::kAborted) return;  // the first reason stays
  follower_.reset();
  law_active_ = false;
  qd_cmd_.setZero();
  reason_ = reason;
  Warn("ABORTED {}: {}", reason, detail);
  Enter(Phase::kAborted, reason + ": " + detail);
}

void HybridForceVelocityComponent::Fail(const std::string& reason, const std::string& detail) {
  follower_.reset();
  law_active_ = false;
  qd_cmd_.setZero();
  reason_ = reason;
  Warn("FAILED {}: {}", reason, detail);
  Enter(Phase::kFailed, reason + ": " + detail);
}

void HybridForceVelocityComponent::Reject(int64_t stamp_ns, const std::string& code,
                                          const std::string& text) {
  rejected_stamp_ns_ = stamp_ns;
  rejection_ = code + ": " + text;
  Warn("refused: {}", rejection_);
  PublishStatus();
}

void HybridForceVelocityComponent::PublishJointCommand() {
  if (!have_command_) return;
  ssg_msgs_JointState m{};
  dds::Borrow(m.header.frame_id, frame_empty_);
  dds::Borrow(m.name, joint_name_ptrs_);
  dds::Borrow(m.position_rad, q_cmd_.data(), arm::kNumJoints);
  dds::Borrow(m.velocity_radps, qd_cmd_.data(), arm::kNumJoints);
  joint_command_->Publish(m);
}

void HybridForceVelocityComponent::PublishExternalWrench(const control::Wrench6& f_ext_B) {
  ssg_msgs_Wrench w{};
  dds::Borrow(w.header.frame_id, base_frame_id_);
  w.force_n = ToMsg(Eigen::Vector3d(f_ext_B.head<3>()));
  w.torque_nm = ToMsg(Eigen::Vector3d(f_ext_B.tail<3>()));
  external_wrench_->Publish(w);
}

void HybridForceVelocityComponent::PublishStatus() {
  ssg_msgs_ControllerStatus s{};
  dds::Borrow(s.header.frame_id, base_frame_id_);
  s.phase = PhaseToMsg(phase_);
  dds::Borrow(s.reason, reason_);
  dds::Borrow(s.detail, detail_);
  dds::Borrow(s.rejection, rejection_);
  s.command_stamp_ns = command_stamp_ns_;
  s.rejected_stamp_ns = rejected_stamp_ns_;
  const bool grasp = phase_ >= Phase::kBias && phase_ <= Phase::kFailed;
  s.force_setpoint_n = grasp ? law_out_.force_setpoint_n : 0.0;
  s.normal_force_n = grasp ? law_out_.normal_force_n : 0.0;
  s.table_contact = grasp && law_out_.table_contact;
  s.height_m = have_q_ ? HeightAboveTable(model_->CalcHandPose(q_meas_)) : 0.0;
  s.slide_distance_m = grasp ? law_->slide_distance_m() : 0.0;
  s.alpha_rad = grasp ? alpha_rad_ : 0.0;
  s.close_sent = close_sent_;
  s.tracking_error_rad = have_command_ ? (q_cmd_ - q_meas_).cwiseAbs().maxCoeff() : 0.0;
  s.missed_deadlines = missed_deadlines();
  s.wrench_age_s = monitor_->wrench_age_s();
  s.joint_state_age_s = monitor_->joint_state_age_s();
  status_->Publish(s);
  const int64_t now = NowNs();
  next_status_ns_ = now + static_cast<int64_t>(status_period_s_ * 1e9);
}

}  // namespace ssg::controller

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::controller::HybridForceVelocityComponent>(
      "ssg.controller.hybrid_force_velocity");
}
