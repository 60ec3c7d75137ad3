#include "hybrid_force_velocity_component.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "ssg/control/sensor_tool.h"
#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"
#include "ssg/msgs/views.h"

namespace ssg::controller {
namespace {

using control::ArmController;

constexpr const char* kFlangeLink = "iiwa_link_ee";

ssg_msgs_ControllerPhase ToMsg(ArmController::Phase phase) {
  using P = ArmController::Phase;
  switch (phase) {
    case P::kWaiting:
      return ssg_msgs_CONTROLLER_WAITING;
    case P::kIdle:
      return ssg_msgs_CONTROLLER_IDLE;
    case P::kTrajectory:
      return ssg_msgs_CONTROLLER_TRAJECTORY;
    case P::kHold:
      return ssg_msgs_CONTROLLER_HOLD;
    case P::kBias:
      return ssg_msgs_CONTROLLER_BIAS;
    case P::kDescend:
      return ssg_msgs_CONTROLLER_DESCEND;
    case P::kSlide:
      return ssg_msgs_CONTROLLER_SLIDE;
    case P::kPostContactSlide:
      return ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE;
    case P::kDone:
      return ssg_msgs_CONTROLLER_DONE;
    case P::kFailed:
      return ssg_msgs_CONTROLLER_FAILED;
    case P::kAborted:
      return ssg_msgs_CONTROLLER_ABORTED;
  }
  return ssg_msgs_CONTROLLER_ABORTED;
}

}  // namespace

template <typename Archive>
void HybridForceVelocityComponent::Params::Describe(Archive* a) {
  a->Visit("rate_hz", &rate_hz, {"Hz", 10.0, 4000.0, "control rate (the arm's servo rate)"});
  a->Visit("status_rate_hz", &status_rate_hz,
           {"Hz", 0.1, 1000.0, "rate of controller_status (phase changes are published at once)"});
  a->Visit("urdf_file", &urdf_file,
           CellQuantity({"robot model; empty = the installed iiwa7_ssg.urdf"}));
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
  a->Visit("", &controller);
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

  control::SensorTool sensor;
  try {
    sensor = control::ReadSensorToolFile(urdf, kFlangeLink, p_.sensor_link);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(std::string(e.what()) + " (parameters urdf_file, sensor_link)");
  }
  control::ToolInertia tool = sensor.tool;
  if (p_.tool_mass_kg >= 0) {
    tool.mass_kg = p_.tool_mass_kg;
    tool.p_S_com_m = p_.tool_com_m;
    const auto& I = p_.tool_inertia_kgm2;
    tool.I_com_S_kgm2 << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  }
  ArmController::Params cp = p_.controller;
  cp.period_s = 1.0 / p_.rate_hz;
  cp.status_period_s = 1.0 / p_.status_rate_hz;
  cp.base_frame_id = p_.base_frame_id;
  try {
    controller_ = std::make_unique<ArmController>(cp, *model_, sensor.X_flange_sensor, tool);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  DeclarePeriodic("control", p_.rate_hz, [this] {
    controller_->Tick(NowNs());
    Publish();
  });
  Info("sensor frame S = '{}', tool below it: {} ({:.3f} kg, CoM {:.4f} {:.4f} {:.4f} m in S)",
       p_.sensor_link, fmt::join(sensor.links, ", "), tool.mass_kg, tool.p_S_com_m.x(),
       tool.p_S_com_m.y(), tool.p_S_com_m.z());
}

void HybridForceVelocityComponent::OnActivate() { controller_->Activate(); }

// --- Inputs: one decode per message type, then the controller's event -------------

void HybridForceVelocityComponent::OnJointState(const ssg_msgs_JointState& msg) {
  const auto js = msgs::DecodeJointState(msg, joint_names_);
  if (!js) {
    controller_->OnJointStateRefused(NowNs(), js.error);
  } else {
    std::optional<arm::JointVector> qd;
    if (js->velocity_radps.size() != 0) qd = arm::JointVector(js->velocity_radps);
    controller_->OnJointState(NowNs(), js->stamp_ns, arm::JointVector(js->position_rad), qd);
  }
  Publish();
}

void HybridForceVelocityComponent::OnWrench(const ssg_msgs_Wrench& msg) {
  control::Wrench6 w;
  w << msgs::ToEigen(msg.force_n), msgs::ToEigen(msg.torque_nm);
  controller_->OnWrench(NowNs(), p_.negate_wrench ? control::Wrench6(-w) : w);
  Publish();
}

void HybridForceVelocityComponent::OnTrajectory(const ssg_msgs_JointTrajectory& msg) {
  const auto decoded = msgs::DecodeJointTrajectory(msg, joint_names_);
  if (!decoded) {
    controller_->OnTrajectoryRefused(NowNs(), msg.header.stamp_ns, decoded.error);
  } else {
    std::vector<control::TrajectoryFollower::Point> points(decoded->size());
    bool velocities = !points.empty();
    for (size_t k = 0; k < points.size(); ++k) {
      const msgs::JointTrajectoryPointValues& v = (*decoded)[k];
      points[k].time_s = v.time_s;
      points[k].q_rad = v.position_rad;
      if (v.velocity_radps.size() != 0) points[k].qd_radps = v.velocity_radps;
      velocities = velocities && v.velocity_radps.size() != 0;
    }
    controller_->OnTrajectory(NowNs(), msg.header.stamp_ns, std::move(points), velocities);
  }
  Publish();
}

void HybridForceVelocityComponent::OnGoal(const ssg_msgs_GraspConfiguration& msg) {
  ArmController::GraspGoal g;
  g.stamp_ns = msg.header.stamp_ns;
  g.frame_id = msgs::Text(msg.header.frame_id);
  g.name = msgs::Text(msg.name);
  g.object_id = msg.object_id;
  g.approach_axis = msgs::ToEigen(msg.approach_axis);
  g.alignment_angle_rad = msg.alignment_angle_rad;
  if (msg.has_object_distance) g.object_distance_m = msg.object_distance_m;
  controller_->OnGoal(NowNs(), g);
  Publish();
}

void HybridForceVelocityComponent::OnCommand(const ssg_msgs_ControllerCommand& msg) {
  ArmController::Command command;
  switch (msg.command) {
    case ssg_msgs_CONTROLLER_CMD_HOLD:
      command = ArmController::Command::kHold;
      break;
    case ssg_msgs_CONTROLLER_CMD_ABORT:
      command = ArmController::Command::kAbort;
      break;
    case ssg_msgs_CONTROLLER_CMD_RESET:
      command = ArmController::Command::kReset;
      break;
    default:
      Warn("ignoring command with unknown value {} (known: 0 HOLD, 1 ABORT, 2 RESET)",
           static_cast<int>(msg.command));
      return;
  }
  controller_->OnCommand(NowNs(), msg.header.stamp_ns, command, msgs::Text(msg.reason));
  Publish();
}

// --- Outputs ---------------------------------------------------------------------

void HybridForceVelocityComponent::Publish() {
  for (ArmController::Output& o : controller_->TakeOutputs()) {
    switch (o.kind) {
      case ArmController::Output::Kind::kJointCommand: {
        ssg_msgs_JointState m{};
        dds::Borrow(m.header.frame_id, frame_empty_);
        dds::Borrow(m.name, joint_name_ptrs_);
        dds::Borrow(m.position_rad, o.q_rad.data(), arm::kNumJoints);
        dds::Borrow(m.velocity_radps, o.qd_radps.data(), arm::kNumJoints);
        joint_command_->Publish(m);
        break;
      }
      case ArmController::Output::Kind::kExternalWrench: {
        ssg_msgs_Wrench w{};
        dds::Borrow(w.header.frame_id, p_.base_frame_id);
        w.force_n = msgs::ToMsg(Eigen::Vector3d(o.wrench_B.head<3>()));
        w.torque_nm = msgs::ToMsg(Eigen::Vector3d(o.wrench_B.tail<3>()));
        external_wrench_->Publish(w);
        break;
      }
      case ArmController::Output::Kind::kStatus:
        PublishStatus(o.status);
        break;
      case ArmController::Output::Kind::kCloseGripper: {
        ssg_msgs_GripperCommand c{};
        dds::Borrow(c.header.frame_id, frame_empty_);
        c.command = ssg_msgs_GRIPPER_CLOSE;
        close_gripper_->Publish(c);
        break;
      }
      case ArmController::Output::Kind::kInfo:
        Info("{}", o.text);
        break;
      case ArmController::Output::Kind::kWarning:
        Warn("{}", o.text);
        break;
    }
  }
}

void HybridForceVelocityComponent::PublishStatus(const ArmController::Status& st) {
  ssg_msgs_ControllerStatus s{};
  dds::Borrow(s.header.frame_id, p_.base_frame_id);
  s.phase = ToMsg(st.phase);
  dds::Borrow(s.reason, st.reason);
  dds::Borrow(s.detail, st.detail);
  dds::Borrow(s.rejection, st.rejection);
  s.command_stamp_ns = st.command_stamp_ns;
  s.rejected_stamp_ns = st.rejected_stamp_ns;
  s.force_setpoint_n = st.force_setpoint_n;
  s.normal_force_n = st.normal_force_n;
  s.table_contact = st.table_contact;
  s.height_m = st.height_m;
  s.slide_distance_m = st.slide_distance_m;
  s.alpha_rad = st.alpha_rad;
  s.close_sent = st.close_sent;
  s.tracking_error_rad = st.tracking_error_rad;
  s.missed_deadlines = missed_deadlines();
  s.wrench_age_s = st.wrench_age_s;
  s.joint_state_age_s = st.joint_state_age_s;
  status_->Publish(s);
}

}  // namespace ssg::controller

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::controller::HybridForceVelocityComponent>(
      "ssg.controller.hybrid_force_velocity");
}
