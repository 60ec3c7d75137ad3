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

double Deg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace

template <typename Archive>
void HybridForceVelocityComponent::Params::Describe(Archive* a) {
  a->Visit("rate_hz", &rate_hz, {"Hz", 10.0, 4000.0, "control rate (the arm's servo rate)"});
  a->Visit("status_rate_hz", &status_rate_hz,
           {"Hz", 0.1, 1000.0, "rate of controller_status (phase changes are published at once)"});
  a->Visit("urdf_file", &urdf_file, {"robot model; empty = the installed iiwa7_ssg.urdf"});
  a->Visit("sensor_link", &sensor_link,
           {"URDF link whose frame is the F/T sensor frame S (rigidly below the flange)"});
  a->Visit("base_frame_id", &base_frame_id,
           {"frame of the goal's vectors and the outputs' headers (the arm base)"});
  a->Visit("negate_wrench", &negate_wrench,
           {"negate the raw reading (a source that reports the wrench ON the tool)"});
  a->Visit("tool_mass_kg", &tool_mass_kg,
           {"kg", -1.0, 50.0, "mass below the sensor; < 0 = the URDF's links below sensor_link"});
  a->Visit("tool_com_m", &tool_com_m,
           {"m", -1.0, 1.0, "tool CoM in S (used when tool_mass_kg >= 0)"});
  a->Visit("tool_inertia_kgm2", &tool_inertia_kgm2,
           {"kg*m^2", -10.0, 10.0,
            "tool inertia about its CoM in S axes: Ixx Iyy Izz Ixy Ixz Iyz (used when "
            "tool_mass_kg >= 0)"});
  a->Visit("gravity_mps2", &gravity_mps2, {"m/s^2", -20.0, 20.0, "gravity in the base frame"});
  a->Visit("acceleration_filter_tau_s", &acceleration_filter_tau_s,
           {"s", 0.0, 1.0, "low-pass of q̈ (differentiated q̇) for the inertial compensation"});
  a->Visit("table_height_m", &table_height_m,
           {"m", -2.0, 2.0,
            "table plane: the point (0, 0, table_height_m) of the base frame lies on it"});
  a->Visit("table_normal", &table_normal,
           {"", -1.0, 1.0, "table normal in the base frame, pointing up (normalised)"});
  a->Visit("object_distance_m", &object_distance_m,
           {"m", 0.0, 1.0,
            "x-y distance from the scoop tip to the object at the descent start when the goal "
            "has none (d of eq. 3.3.9; the pre-grasp of section 3.3.2 leaves 3 cm)"});
  a->Visit("max_approach_misalignment_rad", &max_approach_misalignment_rad,
           {"rad", 0.0, M_PI,
            "refuse a goal whose approach axis is further than this from the hand's {H} y"});
  a->Visit("", &law);  // the hybrid force-velocity law (ssg::control, docs/control.md)
  a->Visit("bias", &bias);
  a->Visit("bias_timeout_s", &bias_timeout_s,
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

  DeclareParams("", &p_);
}

HybridForceVelocityComponent::~HybridForceVelocityComponent() = default;

void HybridForceVelocityComponent::OnConfigure() {
  const std::string urdf = p_.urdf_file.empty() ? arm::RobotModel::DefaultUrdfPath() : p_.urdf_file;
  model_ = std::make_unique<arm::RobotModel>(arm::RobotModel::FromUrdfFile(urdf));
  joint_names_.clear();
  for (const auto& j : model_->joints()) joint_names_.push_back(j.name);
  joint_name_ptrs_.clear();
  for (auto& n : joint_names_) joint_name_ptrs_.push_back(n.data());

  SensorTool sensor;
  try {
    sensor = ReadSensorToolFile(urdf, kFlangeLink, p_.sensor_link);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) + " (parameters urdf_file, sensor_link)");
  }
  X_7_sensor_ = model_->X_7_flange() * sensor.X_flange_sensor;
  control::ToolInertia tool = sensor.tool;
  if (p_.tool_mass_kg >= 0) {
    tool.mass_kg = p_.tool_mass_kg;
    tool.p_S_com_m = p_.tool_com_m;
    const auto& I = p_.tool_inertia_kgm2;
    tool.I_com_S_kgm2 << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  }
  compensator_ = std::make_unique<control::WrenchCompensator>(tool, p_.gravity_mps2);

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

  table_normal_ = p_.table_normal;
  if (table_normal_.norm() < 1e-6) throw ParameterError("parameter 'table_normal' is zero");
  table_normal_.normalize();
  table_offset_m_ = table_normal_.dot(Eigen::Vector3d(0, 0, p_.table_height_m));

  try {
    law_ = std::make_unique<Law>(p_.law);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) +
                         " (parameters contact_on_n = " + std::to_string(p_.law.contact_on_n) +
                         ", contact_off_n = " + std::to_string(p_.law.contact_off_n) + ")");
  }
  bias_ = std::make_unique<control::BiasEstimator>(p_.bias);
  if (p_.bias_timeout_s < p_.bias.window_s)
    throw ParameterError("parameter 'bias_timeout_s' = " + std::to_string(p_.bias_timeout_s) +
                         " s is shorter than 'bias_window_s' = " +
                         std::to_string(p_.bias.window_s) + " s: no bias could ever be taken");

  control::SafetyMonitor::Params sp = p_.safety;
  sp.q_min_rad = model_->lower_limits();
  sp.q_max_rad = model_->upper_limits();
  monitor_ = std::make_unique<control::SafetyMonitor>(sp);

  dls_ = std::make_unique<control::DampedLeastSquares>(
      p_.dls,
      control::DampedLeastSquares::Limits{model_->lower_limits(), model_->upper_limits(),
                                          model_->velocity_limits() * p_.cartesian_velocity_scale});

  trajectory_limits_.lower_rad = model_->lower_limits();
  trajectory_limits_.upper_rad = model_->upper_limits();
  trajectory_limits_.velocity_radps = model_->velocity_limits();
  trajectory_limits_.start_tolerance_rad = p_.trajectory_start_tolerance_rad;
  trajectory_limits_.velocity_tolerance = p_.trajectory_velocity_tolerance;
  trajectory_limits_.blend_s = p_.trajectory_blend_s;

  period_s_ = 1.0 / p_.rate_hz;
  status_period_s_ = 1.0 / p_.status_rate_hz;
  DeclarePeriodic("control", p_.rate_hz, [this] { Tick(); });
  Info("sensor frame S = '{}', tool below it: {} ({:.3f} kg, CoM {:.4f} {:.4f} {:.4f} m in S)",
       p_.sensor_link, fmt::join(sensor.links, ", "), tool.mass_kg, tool.p_S_com_m.x(),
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
    const double a =
        p_.acceleration_filter_tau_s > 0 ? 1.0 - std::exp(-dt / p_.acceleration_filter_tau_s) : 1.0;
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
  raw_wrench_S_ = p_.negate_wrench ? control::Wrench6(-w) : w;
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
  if ((stamp - now) * 1e-9 > p_.max_trajectory_delay_s) {
    Reject(stamp, "bad_trajectory",
           fmt::format("stamped {:.3f} s in the future (max_trajectory_delay_s = {} s): a clock "
                       "of another source?",
                       (stamp - now) * 1e-9, p_.max_trajectory_delay_s));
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
  if (!frame.empty() && frame != p_.base_frame_id) {
    Reject(stamp, "bad_goal",
           fmt::format("approach_axis is in frame '{}'; the controller works in '{}' "
                       "(parameter base_frame_id)",
                       frame, p_.base_frame_id));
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
  if (misalignment > p_.max_approach_misalignment_rad) {
    Reject(stamp, "bad_goal",
           fmt::format("the hand's approach axis ({{H}} y) is {:.1f} deg from the goal's in the "
                       "table plane (at most {:.1f} deg, max_approach_misalignment_rad): is the "
                       "arm at the pre-grasp pose?",
                       Deg(misalignment), Deg(p_.max_approach_misalignment_rad)));
    return;
  }
  goal_.n_B = n;
  goal_.approach_B = a_unit;
  goal_.tilt_axis_B = a_unit.cross(n).normalized();  // {H} x at the grasp (Fig. 3.17)
  goal_.alpha_target_rad = alpha;
  goal_object_distance_m_ = msg.has_object_distance ? msg.object_distance_m : p_.object_distance_m;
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
      if (tw > p_.safety.wrench_timeout_s || tj > p_.safety.joint_state_timeout_s) {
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
                             monitor_->wrench_age_s(), p_.safety.wrench_timeout_s);
        break;
      case control::AbortReason::kJointStateTimeout:
        detail = fmt::format("no joint state for {:.3f} s (joint_state_timeout_s = {} s)",
                             monitor_->joint_state_age_s(), p_.safety.joint_state_timeout_s);
        break;
      case control::AbortReason::kForceLimit:
        detail = fmt::format("external force {:.2f} N above force_limit_n = {} N",
                             f_ext_B.head<3>().norm(), p_.safety.force_limit_n);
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
      } else if (phase_time_s_ > p_.bias_timeout_s) {
        Fail("bias_not_settled",
             fmt::format("no {:.2f} s at rest with a steady wrench within bias_timeout_s = {} s",
                         p_.bias.window_s, p_.bias_timeout_s));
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
                          law_->slide_distance_m(), p_.law.post_contact_slide_s));
        break;
      case Law::Phase::kDone:  // reported once the ramp to rest is over (below)
        break;
      case Law::Phase::kFailed:
        Fail(ToString(law_->failure()),
             law_->failure() == Law::Failure::kTableNotFound
                 ? fmt::format("no table contact within {} s (height {:.4f} m)",
                               p_.law.max_descent_time_s, height_m_)
                 : fmt::format("no object within {} m of slide", p_.law.max_slide_distance_m));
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
  dds::Borrow(w.header.frame_id, p_.base_frame_id);
  w.force_n = ToMsg(Eigen::Vector3d(f_ext_B.head<3>()));
  w.torque_nm = ToMsg(Eigen::Vector3d(f_ext_B.tail<3>()));
  external_wrench_->Publish(w);
}

void HybridForceVelocityComponent::PublishStatus() {
  ssg_msgs_ControllerStatus s{};
  dds::Borrow(s.header.frame_id, p_.base_frame_id);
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
