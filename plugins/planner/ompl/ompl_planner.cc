#include "ompl_planner.h"

#include <cmath>

#include "ssg/arm/arm_error.h"
#include "ssg/arm/gripper_geometry.h"
#include "ssg/arm_msgs/joint_trajectory_msg.h"
#include "ssg/framework/error.h"
#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"

namespace ssg::planner {

namespace {
constexpr size_t kDetectionHistory = 64;
}  // namespace
namespace {

arm::ObjectBox ToBox(const ssg_msgs_OrientedBox& b) {
  arm::ObjectBox box;
  const Eigen::Quaterniond quat = msgs::ToEigen(b.pose.orientation);
  if (!(std::abs(quat.norm() - 1.0) < 1e-3))
    throw arm::ArmError("object " + std::to_string(b.id) + " has a non-unit orientation");
  box.X_base_object.linear() = quat.normalized().toRotationMatrix();
  box.X_base_object.translation() = msgs::ToEigen(b.pose.position_m);
  box.size_m = Eigen::Vector3d(b.w_m, b.l_m, b.h_m);
  arm::ValidateObjectBox(box, "object " + std::to_string(b.id));
  return box;
}

}  // namespace

OmplPlanner::OmplPlanner() {
  trajectory_ = &DeclareOutput<ssg_msgs_JointTrajectory>("trajectory", Qos::Reliable(4));
  status_ = &DeclareOutput<ssg_msgs_TaskStatus>("status", Qos::Reliable(16));
  DeclareInput<ssg_msgs_DetectedObjects>(
      "objects", Qos::Reliable(4),
      [this](const ssg_msgs_DetectedObjects& m, const SampleInfo&) { OnObjects(m); });
  DeclareInput<ssg_msgs_GraspConfiguration>(
      "configuration", Qos::Reliable(4),
      [this](const ssg_msgs_GraspConfiguration& m, const SampleInfo&) { OnConfiguration(m); });
  DeclareInput<ssg_msgs_JointState>(
      "joint_states", Qos::Sensor(),
      [this](const ssg_msgs_JointState& m, const SampleInfo&) { OnJointState(m); });
  DeclareInput<ssg_msgs_TaskStatus>(
      "task_status", Qos::Reliable(16),
      [this](const ssg_msgs_TaskStatus& m, const SampleInfo&) { OnTaskStatus(m); });

  DeclareString("planner", "RRTConnect", arm::PlannerNames(), "OMPL planner (thesis: RRTConnect)");
  DeclareDouble("range_rad", 0.0, 0.0, 10.0, "rad",
                "longest tree edge in joint space; 0 = OMPL's default (20% of the extent)");
  DeclareDouble("timeout_s", 1.0, 1e-3, 60.0, "s", "planning time limit per request");
  DeclareDouble("resolution_rad", 0.01, 1e-4, 0.2, "rad",
                "longest joint-space step between collision checks along a motion");
  DeclareString(
      "simplify", "shortcut", {"none", "shortcut", "ompl_default"},
      "path simplification: vertex reduction + shortcuts, OMPL's full simplifyMax, or none");
  DeclareBool("try_direct", true, "return the straight joint-space motion when it is free");
  DeclareDouble(
      "velocity_scale", 0.5, 0.01, 1.0, "",
      "share of the joint velocity limits (98-180 deg/s, appendix A.2) the trajectory uses");
  DeclareDouble("carry_velocity_scale", 0.5, 0.01, 1.0, "",
                "the same share for the carry of the grasped object to q_final");
  DeclareDouble("carry_hand_speed_mps", 0.10, 0.0, 2.0, "m/s",
                "largest speed of the hand on the carry (thesis ch. 4: about 10 cm/s); 0 = "
                "joint limits only");
  DeclareDouble("acceleration_radps2", 2.0, 0.01, 20.0, "rad/s^2", "joint acceleration limit");
  DeclareDouble("sample_period_s", 0.02, 1e-3, 1.0, "s", "time between trajectory points");
  DeclareDouble("table_height_m", -0.02, -1.0, 1.0, "m", "table top in the base frame");
  DeclareDouble("target_margin_m", 0.005, 0.0, 0.05, "m", "growth of the target's box");
  DeclareDouble("obstacle_margin_m", 0.02, 0.0, 0.2, "m", "growth of the other objects' boxes");
  DeclareDouble("pre_grasp_standoff_m", arm::kThesisPreGraspStandoffM, 0.05, 0.5, "m",
                "palm to the target's near face at the pre-grasp (thesis eqs. 3.3.1/3.3.3: "
                "0.1)");
  DeclareDouble("clear_fingers_standoff_m", 0.0, 0.0, 0.5, "m",
                "when the open fingers collide with the target at every pre-grasp, the "
                "standoff tried next (their tips clear of it); 0 = none");
  DeclareInt("seed", 1, 0, 1 << 30, "", "OMPL random seed (process-wide, set once)");
  DeclareString("urdf_file", "", {}, "robot model; empty = the installed iiwa7_ssg.urdf");
  DeclareString("frame_id", "base", {}, "frame of the trajectory header");
}

OmplPlanner::~OmplPlanner() = default;

void OmplPlanner::OnConfigure() {
  const auto& p = parameters();
  const std::string urdf = p.GetString("urdf_file");
  model_ = std::make_unique<arm::RobotModel>(urdf.empty() ? arm::RobotModel::LoadDefault()
                                                          : arm::RobotModel::FromUrdfFile(urdf));
  world_ = std::make_unique<arm::CollisionWorld>(*model_);
  arm::MotionPlanner::SeedRandomness(static_cast<uint32_t>(p.GetInt("seed")));
  planner_ = std::make_unique<arm::MotionPlanner>(world_.get());
  planner_options_.planner = p.GetString("planner");
  planner_options_.range_rad = p.GetDouble("range_rad");
  planner_options_.timeout_s = p.GetDouble("timeout_s");
  planner_options_.resolution_rad = p.GetDouble("resolution_rad");
  planner_options_.simplify = p.GetString("simplify");
  planner_options_.try_direct = p.GetBool("try_direct");
  velocity_limits_ = model_->velocity_limits() * p.GetDouble("velocity_scale");
  carry_velocity_limits_ = model_->velocity_limits() * p.GetDouble("carry_velocity_scale");
  carry_hand_speed_mps_ = p.GetDouble("carry_hand_speed_mps");
  acceleration_limits_ = arm::JointVector::Constant(p.GetDouble("acceleration_radps2"));
  sample_period_s_ = p.GetDouble("sample_period_s");
  scene_.table_height_m = p.GetDouble("table_height_m");
  scene_.target_margin_m = p.GetDouble("target_margin_m");
  scene_.obstacle_margin_m = p.GetDouble("obstacle_margin_m");
  pre_grasp_standoff_m_ = p.GetDouble("pre_grasp_standoff_m");
  clear_fingers_standoff_m_ = p.GetDouble("clear_fingers_standoff_m");
  if (clear_fingers_standoff_m_ > 0 && clear_fingers_standoff_m_ <= pre_grasp_standoff_m_) {
    throw ParameterError(fmt::format(
        "ssg.planner.ompl: parameter 'clear_fingers_standoff_m' = {} m must be 0 (none) or "
        "larger than 'pre_grasp_standoff_m' = {} m: it is the standoff tried after that one",
        clear_fingers_standoff_m_, pre_grasp_standoff_m_));
  }
  frame_id_ = p.GetString("frame_id");
  joint_names_.clear();
  for (const auto& j : model_->joints()) joint_names_.push_back(j.name);
  current_ = arm::HomePosition();
}

void OmplPlanner::OnObjects(const ssg_msgs_DetectedObjects& msg) {
  std::vector<arm::ObjectBox> boxes;
  std::vector<uint32_t> ids;
  try {
    for (uint32_t i = 0; i < msg.objects._length; ++i) {
      boxes.push_back(ToBox(msg.objects._buffer[i]));
      ids.push_back(msg.objects._buffer[i].id);
    }
  } catch (const arm::ArmError& e) {
    Warn("ignoring a detection: {}", e.what());
    return;
  }
  detections_.push_back({msg.header.stamp_ns, std::move(boxes), std::move(ids)});
  while (detections_.size() > kDetectionHistory) detections_.pop_front();
  if (last_target_ < 0) objects_ = detections_.back().objects;
}

void OmplPlanner::OnJointState(const ssg_msgs_JointState& msg) {
  if (msg.position_rad._length != arm::kNumJoints) return;
  arm::JointVector q;
  for (int i = 0; i < arm::kNumJoints; ++i) q[i] = msg.position_rad._buffer[i];
  if (!q.allFinite()) return;
  current_ = q;
  have_current_ = true;
}

void OmplPlanner::OnConfiguration(const ssg_msgs_GraspConfiguration& msg) {
  const std::string config = msg.name ? msg.name : "";
  if (detections_.empty()) {
    Fail("bad_request", "configuration for object " + std::to_string(msg.object_id) +
                            " before any detection");
    return;
  }
  // The detection the configuration was selected from; the last one if it is gone.
  const Detection* d = &detections_.back();
  for (const auto& e : detections_)
    if (e.stamp_ns == msg.header.stamp_ns) d = &e;
  int target = -1;
  for (size_t i = 0; i < d->ids.size(); ++i)
    if (d->ids[i] == msg.object_id) target = static_cast<int>(i);
  if (target < 0) {
    Fail("bad_request", "configuration for object " + std::to_string(msg.object_id) +
                            ", which is not in its detection (" + std::to_string(d->ids.size()) +
                            " objects)");
    return;
  }
  objects_ = d->objects;
  try {
    // The open fingers of this configuration are part of the hand on the way there.
    world_->SetFingerShapes(arm::OpenFingerShapes(msg.theta_left_rad, msg.theta_right_rad));
    const arm::GraspPlan plan =
        arm::PlanToPreGrasp(config, objects_, target, arm::HomePosition(), scene_, planner_options_,
                            {}, world_.get(), planner_.get(), pre_grasp_standoff_m_,
                            clear_fingers_standoff_m_);
    last_target_ = target;
    last_config_ = config;
    Report(plan, "home -> pre-grasp (" + config + ")", velocity_limits_);
  } catch (const arm::ArmError& e) {
    Fail("bad_request", e.what());
  }
}

void OmplPlanner::OnTaskStatus(const ssg_msgs_TaskStatus& msg) {
  if (msg.state != ssg_msgs_TASK_RETURNING) return;
  if (last_target_ < 0) {
    Fail("bad_request", "asked to return to q_final before any pre-grasp was planned");
    return;
  }
  try {
    // Closed around the object: the carried box stands for both.
    world_->SetFingerShapes({});
    const arm::GraspPlan plan =
        arm::PlanCarryToFinal(last_config_, objects_, last_target_, current_, scene_,
                              planner_options_, world_.get(), planner_.get());
    Report(plan,
           std::string("current -> final") +
               (have_current_ ? "" : " (no joint state received: from q_home)"),
           carry_velocity_limits_, carry_hand_speed_mps_);
  } catch (const arm::ArmError& e) {
    Fail("bad_request", e.what());
  }
}

void OmplPlanner::Report(const arm::GraspPlan& plan, const std::string& what,
                         const arm::JointVector& velocity_limits, double hand_speed_mps) {
  if (!plan.success) {
    Fail(plan.failure, what + ": " + plan.detail);
    return;
  }
  const arm::HandSpeedLimit hand_speed{hand_speed_mps > 0 ? model_.get() : nullptr,
                                      hand_speed_mps};
  const auto timed = arm::TimeParameterize(plan.plan.path, velocity_limits, acceleration_limits_,
                                           sample_period_s_, hand_speed);
  arm_msgs::JointTrajectoryMsg m(timed, joint_names_, frame_id_);
  trajectory_->Publish(m.msg());
  const std::string detail = fmt::format(
      "{}: {} waypoints, {:.3f} rad, {:.2f} s, hand at most {:.2f} m/s, planned in {:.2f} ms ({} "
      "collision checks){}",
      what, plan.plan.path.size(), plan.plan.path_length_rad, timed.back().time_s,
      arm::PeakHandSpeed(*model_, timed), plan.plan.planning_time_s * 1e3,
      plan.plan.collision_checks,
      plan.pre_grasp.success
          ? fmt::format(", {} side{}, standoff {:.3f} m{}", arm::ToString(plan.pre_grasp.side),
                        plan.pre_grasp.turned ? " of the turned box" : "", plan.standoff_m,
                        plan.standoff_m != pre_grasp_standoff_m_
                            ? " (the open fingers collide with the target nearer)"
                            : "")
          : "");
  Info("{}", detail);
  ssg_msgs_TaskStatus s{};
  s.state = ssg_msgs_TASK_PLANNING;
  s.attempt = 1;
  dds::Borrow(s.header.frame_id, frame_id_);
  dds::Borrow(s.detail, detail);
  status_->Publish(s);
}

void OmplPlanner::Fail(const std::string& failure, const std::string& detail) {
  const std::string text = failure + ": " + detail;
  Warn("{}", text);
  ssg_msgs_TaskStatus s{};
  s.state = ssg_msgs_TASK_FAILED;
  s.attempt = 1;
  dds::Borrow(s.header.frame_id, frame_id_);
  dds::Borrow(s.detail, text);
  status_->Publish(s);
}


}  // namespace ssg::planner

SSG_REGISTER_PLUGINS(registry) { registry.Add<ssg::planner::OmplPlanner>("ssg.planner.ompl"); }
