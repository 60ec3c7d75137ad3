// JSON printers of the ssg/msgs.idl topic types, for tools that read topics by type
// name (ssg echo). One JSON object per sample; field names are the IDL names, nested
// structs are objects, enums their names, non-finite numbers null (JSON has no NaN).

#include <charconv>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <utility>

#include "ssg/msgs/types.h"

namespace ssg::msgs {
namespace {

// Insertion order keeps the fields in IDL order; nlohmann::json would sort them.
using Json = nlohmann::ordered_json;

std::string Dump(const Json& j) {
  // Strings come off the wire unchecked; invalid UTF-8 must not make a printer throw.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json Str(const char* s) { return s != nullptr ? s : ""; }

// nlohmann would print non-finite numbers as null too, but only at dump time; doing
// it here keeps the rule visible and independent of how the object is serialised.
Json Real(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// A float widened to double prints as 0.10000000149011612; the double nearest to the
// float's shortest decimal form prints as 0.1 and still reads back as the same float.
Json Real(float v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  double d = v;
  if (ec == std::errc()) std::from_chars(buf, end, d);
  return d;
}

template <typename Enum>
Json EnumName(Enum e) {
  const std::string name = ToString(e);
  // Keep the number of a value this build does not know; "UNKNOWN" alone loses it.
  if (name == "UNKNOWN") return "UNKNOWN(" + std::to_string(static_cast<int64_t>(e)) + ")";
  return name;
}

// A sequence with a length but no buffer is malformed; print it as empty, not crash.
template <typename Seq>
uint32_t Length(const Seq& s) {
  return s._buffer != nullptr ? s._length : 0;
}

template <typename Seq, typename ToJson>
Json Array(const Seq& s, ToJson to_json) {
  Json a = Json::array();
  for (uint32_t i = 0; i < Length(s); ++i) a.push_back(to_json(s._buffer[i]));
  return a;
}

Json RealArray(const dds_sequence_double& s) {
  return Array(s, [](double v) { return Real(v); });
}

Json StrArray(const dds_sequence_string& s) {
  return Array(s, [](const char* v) { return Str(v); });
}

Json ToJson(const ssg_core_Header& h) {
  return Json{{"stamp_ns", h.stamp_ns}, {"frame_id", Str(h.frame_id)}, {"seq", h.seq}};
}

Json ToJson(const Vector3& v) { return Json{{"x", Real(v.x)}, {"y", Real(v.y)}, {"z", Real(v.z)}}; }

Json ToJson(const Quaternion& q) {
  return Json{{"x", Real(q.x)}, {"y", Real(q.y)}, {"z", Real(q.z)}, {"w", Real(q.w)}};
}

Json ToJson(const Pose& p) {
  return Json{{"position_m", ToJson(p.position_m)}, {"orientation", ToJson(p.orientation)}};
}

Json ToJson(const OrientedBox& b) {
  return Json{{"id", b.id},         {"pose", ToJson(b.pose)}, {"w_m", Real(b.w_m)},
              {"l_m", Real(b.l_m)}, {"h_m", Real(b.h_m)},     {"point_count", b.point_count}};
}

Json ToJson(const JointTrajectoryPoint& p) {
  return Json{{"time_from_start_ns", p.time_from_start_ns},
              {"position_rad", RealArray(p.position_rad)},
              {"velocity_radps", RealArray(p.velocity_radps)},
              {"acceleration_radps2", RealArray(p.acceleration_radps2)}};
}

// Topic types. `full` only matters for PointCloud, the one type whose samples are
// too large to print whole by default (a VGA cloud is ~920 000 numbers).

Json ToJson(const PoseStamped& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"child_frame_id", Str(m.child_frame_id)},
              {"pose", ToJson(m.pose)}};
}

Json ToJson(const PointCloud& m, bool full) {
  const uint32_t n = Length(m.xyz_m) / 3;
  uint64_t valid = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const float* p = m.xyz_m._buffer + 3 * i;
    // Invalid points are NaN in every coordinate; a point NaN in any one is unusable too.
    if (!std::isnan(p[0]) && !std::isnan(p[1]) && !std::isnan(p[2])) ++valid;
  }
  Json j{{"header", ToJson(m.header)},
         {"width", m.width},
         {"height", m.height},
         // 64-bit: width * height of a malformed sample may not fit in 32 bits.
         {"points", static_cast<uint64_t>(m.width) * m.height},
         {"valid_points", valid}};
  if (full) j["xyz_m"] = Array(m.xyz_m, [](float v) { return Real(v); });
  return j;
}

Json ToJson(const DetectedObjects& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"objects", Array(m.objects, [](const OrientedBox& b) { return ToJson(b); })}};
}

Json ToJson(const GraspConfiguration& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"object_id", m.object_id},
              {"name", Str(m.name)},
              {"theta_left_rad", Real(m.theta_left_rad)},
              {"theta_right_rad", Real(m.theta_right_rad)},
              {"closure_direction", ToJson(m.closure_direction)},
              {"closure_point_m", ToJson(m.closure_point_m)},
              {"approach_axis", ToJson(m.approach_axis)},
              {"alignment_angle_rad", Real(m.alignment_angle_rad)},
              {"has_object_distance", m.has_object_distance},
              {"object_distance_m", Real(m.object_distance_m)}};
}

Json ToJson(const JointState& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"name", StrArray(m.name)},
              {"position_rad", RealArray(m.position_rad)},
              {"velocity_radps", RealArray(m.velocity_radps)},
              {"effort_nm", RealArray(m.effort_nm)}};
}

Json ToJson(const JointTrajectory& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"joint_names", StrArray(m.joint_names)},
              {"points", Array(m.points, [](const JointTrajectoryPoint& p) { return ToJson(p); })}};
}

Json ToJson(const Wrench& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"force_n", ToJson(m.force_n)},
              {"torque_nm", ToJson(m.torque_nm)}};
}

Json ToJson(const Twist& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"linear_mps", ToJson(m.linear_mps)},
              {"angular_radps", ToJson(m.angular_radps)}};
}

Json ToJson(const GripperCommand& m, bool) {
  return Json{{"header", ToJson(m.header)}, {"command", EnumName(m.command)}};
}

Json ToJson(const GripperMotorStatus& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"state", EnumName(m.state)},
              {"finger_position_rad", Real(m.finger_position_rad)},
              {"finger_torque_nm", Real(m.finger_torque_nm)},
              {"scoop_position_rad", Real(m.scoop_position_rad)},
              {"scoop_torque_nm", Real(m.scoop_torque_nm)}};
}

Json ToJson(const TaskStatus& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"state", EnumName(m.state)},
              {"attempt", m.attempt},
              {"detail", Str(m.detail)}};
}

Json ToJson(const ServoCommand& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"finger_goal_rad", Real(m.finger_goal_rad)},
              {"finger_torque_limit_nm", Real(m.finger_torque_limit_nm)},
              {"scoop_goal_rad", Real(m.scoop_goal_rad)},
              {"scoop_torque_limit_nm", Real(m.scoop_torque_limit_nm)}};
}

Json ToJson(const ServoStatus& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"finger_position_rad", Real(m.finger_position_rad)},
              {"finger_velocity_radps", Real(m.finger_velocity_radps)},
              {"finger_load_nm", Real(m.finger_load_nm)},
              {"scoop_position_rad", Real(m.scoop_position_rad)},
              {"scoop_velocity_radps", Real(m.scoop_velocity_radps)},
              {"scoop_load_nm", Real(m.scoop_load_nm)}};
}

Json ToJson(const ObjectState& o) {
  return Json{{"name", Str(o.name)},
              {"pose", ToJson(o.pose)},
              {"linear_velocity_mps", ToJson(o.linear_velocity_mps)},
              {"angular_velocity_radps", ToJson(o.angular_velocity_radps)},
              {"touches_scoop", o.touches_scoop},
              {"touches_fingers", o.touches_fingers},
              {"touches_table", o.touches_table}};
}

Json ToJson(const ObjectStates& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"objects", Array(m.objects, [](const ObjectState& o) { return ToJson(o); })}};
}

// --- Controller (ssg.controller.hybrid_force_velocity) ---

Json ToJson(const ControllerCommand& m, bool) {
  return Json{
      {"header", ToJson(m.header)}, {"command", EnumName(m.command)}, {"reason", Str(m.reason)}};
}

Json ToJson(const ControllerStatus& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"phase", EnumName(m.phase)},
              {"reason", Str(m.reason)},
              {"detail", Str(m.detail)},
              {"command_stamp_ns", m.command_stamp_ns},
              {"rejected_stamp_ns", m.rejected_stamp_ns},
              {"rejection", Str(m.rejection)},
              {"force_setpoint_n", Real(m.force_setpoint_n)},
              {"normal_force_n", Real(m.normal_force_n)},
              {"height_m", Real(m.height_m)},
              {"slide_distance_m", Real(m.slide_distance_m)},
              {"alpha_rad", Real(m.alpha_rad)},
              {"table_contact", m.table_contact},
              {"close_sent", m.close_sent},
              {"tracking_error_rad", Real(m.tracking_error_rad)},
              {"missed_deadlines", m.missed_deadlines},
              {"wrench_age_s", Real(m.wrench_age_s)},
              {"joint_state_age_s", Real(m.joint_state_age_s)}};
}

// --- Task (ssg.task.scoop_grasp) ---

Json ToJson(const TaskOutcome& m, bool) {
  return Json{{"header", ToJson(m.header)},
              {"success", m.success},
              {"failure", Str(m.failure)},
              {"detail", Str(m.detail)},
              {"attempts", m.attempts},
              {"config", Str(m.config)},
              {"perception_s", Real(m.perception_s)},
              {"selection_s", Real(m.selection_s)},
              {"planning_s", Real(m.planning_s)},
              {"execution_s", Real(m.execution_s)}};
}

// The descriptor comes from the same MessageTraits the ports use, so the registry
// cannot pair a printer with another type's descriptor.
template <typename T>
MessageTypeInfo Info() {
  MessageTypeInfo info;
  info.descriptor = ssg::dds::MessageTraits<T>::descriptor();
  info.to_json = [](const void* sample, bool full) {
    return Dump(ToJson(*static_cast<const T*>(sample), full));
  };
  return info;
}

}  // namespace

void RegisterTypes(ssg::TypeRegistry& registry) {
  registry.Add(Info<PoseStamped>());
  registry.Add(Info<PointCloud>());
  registry.Add(Info<DetectedObjects>());
  registry.Add(Info<GraspConfiguration>());
  registry.Add(Info<JointState>());
  registry.Add(Info<JointTrajectory>());
  registry.Add(Info<Wrench>());
  registry.Add(Info<Twist>());
  registry.Add(Info<GripperCommand>());
  registry.Add(Info<GripperMotorStatus>());
  registry.Add(Info<TaskStatus>());
  registry.Add(Info<ServoCommand>());
  registry.Add(Info<ServoStatus>());
  registry.Add(Info<ObjectStates>());
  // Controller.
  registry.Add(Info<ControllerCommand>());
  registry.Add(Info<ControllerStatus>());
  // Task.
  registry.Add(Info<TaskOutcome>());
}

}  // namespace ssg::msgs
