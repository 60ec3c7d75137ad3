// The JSON printers of the message types (what `ssg echo` prints) and the type
// registry that finds them by the type name DDS reports.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "ssg/framework/type_registry.h"
#include "ssg/msgs/types.h"

namespace ssg::msgs {
namespace {

using nlohmann::json;
using ssg::dds::Borrow;

constexpr double kTol = 1e-12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The registry the tests print through: the msgs types on top of a fresh one, so no
// test depends on what another registered into Global().
const TypeRegistry& Registry() {
  static const TypeRegistry* const registry = [] {
    auto* r = new TypeRegistry;
    RegisterTypes(*r);
    return r;
  }();
  return *registry;
}

// Prints `sample` through the registry entry of T and parses the result back.
template <typename T>
json Print(const T& sample, bool full = false) {
  const dds_topic_descriptor_t* desc = ssg::dds::MessageTraits<T>::descriptor();
  const MessageTypeInfo* info = Registry().Find(desc->m_typename);
  if (info == nullptr) {
    ADD_FAILURE() << desc->m_typename << " is not registered";
    return json();
  }
  const std::string text = info->to_json(&sample, full);
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line per sample: " << text;
  return json::parse(text);
}

// Header values shared by the samples; frame_id must outlive the sample (borrowed).
const std::string kFrame = "base_link";

ssg_core_Header MakeHeader() {
  ssg_core_Header h{};
  h.stamp_ns = 1'700'000'000'123'456'789;  // beyond 2^53: must stay an exact integer
  Borrow(h.frame_id, kFrame);
  h.seq = 42;
  return h;
}

void ExpectHeader(const json& j) {
  ASSERT_TRUE(j.is_object()) << j;
  EXPECT_EQ(j.size(), 3u) << j;
  EXPECT_EQ(j.at("stamp_ns").get<int64_t>(), 1'700'000'000'123'456'789);
  EXPECT_EQ(j.at("frame_id"), "base_link");
  EXPECT_EQ(j.at("seq").get<uint32_t>(), 42u);
}

void ExpectVector3(const json& j, double x, double y, double z) {
  EXPECT_NEAR(j.at("x").get<double>(), x, kTol) << j;
  EXPECT_NEAR(j.at("y").get<double>(), y, kTol) << j;
  EXPECT_NEAR(j.at("z").get<double>(), z, kTol) << j;
}

void ExpectDoubles(const json& j, const std::vector<double>& expected) {
  ASSERT_TRUE(j.is_array()) << j;
  ASSERT_EQ(j.size(), expected.size()) << j;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(j[i].get<double>(), expected[i], kTol) << "index " << i;
  }
}

Pose MakePose() {
  Pose p{};
  p.position_m = {0.1, -0.2, 0.3};
  p.orientation = {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
  return p;
}

void ExpectPose(const json& j) {
  ExpectVector3(j.at("position_m"), 0.1, -0.2, 0.3);
  const json& q = j.at("orientation");
  EXPECT_NEAR(q.at("x").get<double>(), 0.0, kTol);
  EXPECT_NEAR(q.at("y").get<double>(), 0.0, kTol);
  EXPECT_NEAR(q.at("z").get<double>(), std::sqrt(0.5), kTol);
  EXPECT_NEAR(q.at("w").get<double>(), std::sqrt(0.5), kTol);
}

TEST(MsgsJsonTest, PoseStamped) {
  PoseStamped m{};
  m.header = MakeHeader();
  const std::string child = "tool0";
  Borrow(m.child_frame_id, child);
  m.pose = MakePose();

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("child_frame_id"), "tool0");
  ExpectPose(j.at("pose"));
}

TEST(MsgsJsonTest, PointCloudSummaryCountsNaNPoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // 3 x 2 organized cloud, two points without a return.
  std::vector<float> xyz = {0.1f, 0.2f, 1.0f, nan, nan, nan, 0.3f, 0.4f, 1.1f,
                            0.5f, 0.6f, 1.2f, nan, nan, nan, 0.7f, 0.8f, 1.3f};
  PointCloud m{};
  m.header = MakeHeader();
  m.width = 3;
  m.height = 2;
  Borrow(m.xyz_m, xyz);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("width").get<uint32_t>(), 3u);
  EXPECT_EQ(j.at("height").get<uint32_t>(), 2u);
  EXPECT_EQ(j.at("points").get<uint64_t>(), 6u);
  EXPECT_EQ(j.at("valid_points").get<uint64_t>(), 4u);
  EXPECT_FALSE(j.contains("xyz_m")) << "the summary must not carry the points";
}

TEST(MsgsJsonTest, PointCloudFullHasPointsWithNaNAsNull) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> xyz = {0.1f, -2.5f, 1e-3f, nan, nan, nan};
  PointCloud m{};
  m.header = MakeHeader();
  m.width = 2;
  m.height = 1;
  Borrow(m.xyz_m, xyz);

  const json j = Print(m, /*full=*/true);
  EXPECT_EQ(j.at("valid_points").get<uint64_t>(), 1u);
  const json& a = j.at("xyz_m");
  ASSERT_TRUE(a.is_array());
  ASSERT_EQ(a.size(), xyz.size());
  for (size_t i = 0; i < 3; ++i) {
    // Exact: the printed number must read back as the very same float.
    EXPECT_EQ(static_cast<float>(a[i].get<double>()), xyz[i]) << "index " << i;
  }
  for (size_t i = 3; i < 6; ++i) EXPECT_TRUE(a[i].is_null()) << "index " << i;
}

TEST(MsgsJsonTest, PointCloudFloatsPrintShort) {
  std::vector<float> xyz = {0.1f, 0.2f, 0.3f};
  PointCloud m{};
  m.width = 1;
  m.height = 1;
  Borrow(m.xyz_m, xyz);
  const std::string text = Registry().Find("ssg::msgs::PointCloud")->to_json(&m, true);
  // Not 0.10000000149011612: the float's own shortest form.
  EXPECT_NE(text.find("[0.1,0.2,0.3]"), std::string::npos) << text;
}

TEST(MsgsJsonTest, DetectedObjects) {
  std::vector<OrientedBox> boxes(2);
  for (uint32_t i = 0; i < 2; ++i) {
    boxes[i].id = i;
    boxes[i].pose = MakePose();
    boxes[i].w_m = 0.05 + i;
    boxes[i].l_m = 0.12 + i;
    boxes[i].h_m = 0.03 + i;
    boxes[i].point_count = 1000 + i;
  }
  DetectedObjects m{};
  m.header = MakeHeader();
  Borrow(m.objects, boxes);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  const json& objects = j.at("objects");
  ASSERT_TRUE(objects.is_array());
  ASSERT_EQ(objects.size(), 2u);
  for (uint32_t i = 0; i < 2; ++i) {
    const json& o = objects[i];
    EXPECT_EQ(o.at("id").get<uint32_t>(), i);
    ExpectPose(o.at("pose"));
    EXPECT_NEAR(o.at("w_m").get<double>(), 0.05 + i, kTol);
    EXPECT_NEAR(o.at("l_m").get<double>(), 0.12 + i, kTol);
    EXPECT_NEAR(o.at("h_m").get<double>(), 0.03 + i, kTol);
    EXPECT_EQ(o.at("point_count").get<uint32_t>(), 1000 + i);
  }
}

TEST(MsgsJsonTest, DetectedObjectsEmpty) {
  DetectedObjects m{};
  m.header = MakeHeader();
  const json j = Print(m);
  EXPECT_TRUE(j.at("objects").is_array());
  EXPECT_TRUE(j.at("objects").empty());
}

TEST(MsgsJsonTest, GraspConfiguration) {
  GraspConfiguration m{};
  m.header = MakeHeader();
  m.object_id = 7;
  const std::string name = "C2";
  Borrow(m.name, name);
  m.theta_left_rad = 0.25;
  m.theta_right_rad = -0.5;
  m.closure_direction = {1.0, 0.0, 0.0};
  m.closure_point_m = {0.4, 0.05, 0.02};
  m.approach_axis = {0.0, -1.0, 0.0};
  m.alignment_angle_rad = 0.1234567890123;
  m.has_object_distance = true;
  m.object_distance_m = 0.0915;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("object_id").get<uint32_t>(), 7u);
  EXPECT_EQ(j.at("name"), "C2");
  EXPECT_NEAR(j.at("theta_left_rad").get<double>(), 0.25, kTol);
  EXPECT_NEAR(j.at("theta_right_rad").get<double>(), -0.5, kTol);
  ExpectVector3(j.at("closure_direction"), 1.0, 0.0, 0.0);
  ExpectVector3(j.at("closure_point_m"), 0.4, 0.05, 0.02);
  ExpectVector3(j.at("approach_axis"), 0.0, -1.0, 0.0);
  EXPECT_NEAR(j.at("alignment_angle_rad").get<double>(), 0.1234567890123, kTol);
  EXPECT_TRUE(j.at("has_object_distance").get<bool>());
  EXPECT_NEAR(j.at("object_distance_m").get<double>(), 0.0915, kTol);
}

TEST(MsgsJsonTest, JointState) {
  std::vector<char*> names = {const_cast<char*>("finger"), const_cast<char*>("scoop")};
  std::vector<double> position = {0.5, -1.25};
  std::vector<double> velocity = {0.01, 0.0};
  std::vector<double> effort = {0.3, 1e-9};
  JointState m{};
  m.header = MakeHeader();
  Borrow(m.name, names);
  Borrow(m.position_rad, position);
  Borrow(m.velocity_radps, velocity);
  Borrow(m.effort_nm, effort);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("name"), json({"finger", "scoop"}));
  ExpectDoubles(j.at("position_rad"), position);
  ExpectDoubles(j.at("velocity_radps"), velocity);
  ExpectDoubles(j.at("effort_nm"), effort);
}

TEST(MsgsJsonTest, JointTrajectory) {
  std::vector<char*> names = {const_cast<char*>("j1"), const_cast<char*>("j2")};
  std::vector<double> p0 = {0.0, 0.1}, v0 = {0.0, 0.0}, a0 = {0.5, -0.5};
  std::vector<double> p1 = {0.2, 0.3}, v1 = {0.1, 0.2}, a1 = {0.0, 0.0};
  std::vector<JointTrajectoryPoint> points(2);
  points[0].time_from_start_ns = 0;
  Borrow(points[0].position_rad, p0);
  Borrow(points[0].velocity_radps, v0);
  Borrow(points[0].acceleration_radps2, a0);
  points[1].time_from_start_ns = 1'500'000'000;
  Borrow(points[1].position_rad, p1);
  Borrow(points[1].velocity_radps, v1);
  Borrow(points[1].acceleration_radps2, a1);
  JointTrajectory m{};
  m.header = MakeHeader();
  Borrow(m.joint_names, names);
  Borrow(m.points, points);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("joint_names"), json({"j1", "j2"}));
  const json& pts = j.at("points");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].at("time_from_start_ns").get<int64_t>(), 0);
  ExpectDoubles(pts[0].at("position_rad"), p0);
  ExpectDoubles(pts[0].at("velocity_radps"), v0);
  ExpectDoubles(pts[0].at("acceleration_radps2"), a0);
  EXPECT_EQ(pts[1].at("time_from_start_ns").get<int64_t>(), 1'500'000'000);
  ExpectDoubles(pts[1].at("position_rad"), p1);
  ExpectDoubles(pts[1].at("velocity_radps"), v1);
  ExpectDoubles(pts[1].at("acceleration_radps2"), a1);
}

TEST(MsgsJsonTest, Wrench) {
  Wrench m{};
  m.header = MakeHeader();
  m.force_n = {1.5, -2.25, 9.81};
  m.torque_nm = {0.01, 0.02, -0.03};

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  ExpectVector3(j.at("force_n"), 1.5, -2.25, 9.81);
  ExpectVector3(j.at("torque_nm"), 0.01, 0.02, -0.03);
}

TEST(MsgsJsonTest, Twist) {
  Twist m{};
  m.header = MakeHeader();
  m.linear_mps = {0.1, 0.0, -0.05};
  m.angular_radps = {0.0, 0.3, 3.141592653589793};

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  ExpectVector3(j.at("linear_mps"), 0.1, 0.0, -0.05);
  ExpectVector3(j.at("angular_radps"), 0.0, 0.3, 3.141592653589793);
}

TEST(MsgsJsonTest, GripperCommand) {
  GripperCommand m{};
  m.header = MakeHeader();
  m.command = ssg_msgs_GRIPPER_CLOSE;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("command"), "CLOSE");
}

TEST(MsgsJsonTest, GripperMotorStatus) {
  GripperMotorStatus m{};
  m.header = MakeHeader();
  m.state = ssg_msgs_GRIPPER_READY_TO_BE_EXTENDED;
  m.finger_position_rad = 1.2;
  m.finger_torque_nm = 0.35;
  m.scoop_position_rad = 2.4;
  m.scoop_torque_nm = 0.7;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("state"), "READY_TO_BE_EXTENDED");
  EXPECT_NEAR(j.at("finger_position_rad").get<double>(), 1.2, kTol);
  EXPECT_NEAR(j.at("finger_torque_nm").get<double>(), 0.35, kTol);
  EXPECT_NEAR(j.at("scoop_position_rad").get<double>(), 2.4, kTol);
  EXPECT_NEAR(j.at("scoop_torque_nm").get<double>(), 0.7, kTol);
}

TEST(MsgsJsonTest, TaskStatus) {
  TaskStatus m{};
  m.header = MakeHeader();
  m.state = ssg_msgs_TASK_SCOOPING;
  m.attempt = 2;
  const std::string detail = "scooping object 3 with \"C1\"\n";  // needs escaping
  Borrow(m.detail, detail);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("state"), "SCOOPING");
  EXPECT_EQ(j.at("attempt").get<uint32_t>(), 2u);
  EXPECT_EQ(j.at("detail"), detail);
}

TEST(MsgsJsonTest, ServoCommand) {
  ServoCommand m{};
  m.header = MakeHeader();
  m.finger_goal_rad = 4.0;
  m.finger_torque_limit_nm = 2.0;
  m.scoop_goal_rad = 2.5;
  m.scoop_torque_limit_nm = kNaN;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_NEAR(j.at("finger_goal_rad").get<double>(), 4.0, kTol);
  EXPECT_NEAR(j.at("finger_torque_limit_nm").get<double>(), 2.0, kTol);
  EXPECT_NEAR(j.at("scoop_goal_rad").get<double>(), 2.5, kTol);
  EXPECT_TRUE(j.at("scoop_torque_limit_nm").is_null());
}

TEST(MsgsJsonTest, ServoStatus) {
  ServoStatus m{};
  m.header = MakeHeader();
  m.finger_position_rad = 1.25;
  m.finger_velocity_radps = -0.5;
  m.finger_load_nm = 1.4;
  m.scoop_position_rad = 2.0;
  m.scoop_velocity_radps = 0.0;
  m.scoop_load_nm = 0.25;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.size(), 7u) << j;
  EXPECT_NEAR(j.at("finger_position_rad").get<double>(), 1.25, kTol);
  EXPECT_NEAR(j.at("finger_velocity_radps").get<double>(), -0.5, kTol);
  EXPECT_NEAR(j.at("finger_load_nm").get<double>(), 1.4, kTol);
  EXPECT_NEAR(j.at("scoop_position_rad").get<double>(), 2.0, kTol);
  EXPECT_NEAR(j.at("scoop_velocity_radps").get<double>(), 0.0, kTol);
  EXPECT_NEAR(j.at("scoop_load_nm").get<double>(), 0.25, kTol);
}

TEST(MsgsJsonTest, ObjectStates) {
  const std::vector<std::string> names = {"cbox", "cbox#1"};
  std::vector<ObjectState> objects(2);
  for (size_t i = 0; i < 2; ++i) {
    Borrow(objects[i].name, names[i]);
    objects[i].pose = MakePose();
    objects[i].linear_velocity_mps = {0.01 * (i + 1), 0.0, -0.02};
    objects[i].angular_velocity_radps = {0.0, 0.5, 0.0};
    objects[i].touches_scoop = i == 1;
  }
  ObjectStates m{};
  m.header = MakeHeader();
  Borrow(m.objects, objects);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  const json& a = j.at("objects");
  ASSERT_TRUE(a.is_array());
  ASSERT_EQ(a.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].at("name"), names[i]);
    ExpectPose(a[i].at("pose"));
    ExpectVector3(a[i].at("linear_velocity_mps"), 0.01 * (i + 1), 0.0, -0.02);
    ExpectVector3(a[i].at("angular_velocity_radps"), 0.0, 0.5, 0.0);
    EXPECT_EQ(a[i].at("touches_scoop"), i == 1);
    EXPECT_EQ(a[i].at("touches_table"), false);
  }
}

TEST(MsgsJsonTest, ObjectStatesEmpty) {
  ObjectStates m{};
  const json j = Print(m);
  EXPECT_TRUE(j.at("objects").is_array());
  EXPECT_TRUE(j.at("objects").empty());
}

// --- Controller (ssg.controller.hybrid_force_velocity) ---

TEST(MsgsJsonTest, ControllerCommand) {
  ControllerCommand m{};
  m.header = MakeHeader();
  m.command = ssg_msgs_CONTROLLER_CMD_RESET;
  const std::string reason = "operator cleared the table";
  Borrow(m.reason, reason);

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.at("command"), "RESET");
  EXPECT_EQ(j.at("reason"), reason);
}

TEST(MsgsJsonTest, TaskOutcome) {
  TaskOutcome m{};
  m.header.frame_id = const_cast<char*>("base");
  m.success = false;
  m.failure = const_cast<char*>("unreachable");
  m.detail = const_cast<char*>("unreachable: 1.9 m away");
  m.attempts = 3;
  m.config = const_cast<char*>("C1");
  m.perception_s = 0.5;
  m.execution_s = 2.25;
  const auto j = nlohmann::json::parse(Registry().Find("ssg::msgs::TaskOutcome")->to_json(&m, false));
  EXPECT_EQ(j["failure"], "unreachable");
  EXPECT_EQ(j["attempts"], 3);
  EXPECT_EQ(j["config"], "C1");
  EXPECT_DOUBLE_EQ(j["execution_s"].get<double>(), 2.25);
  EXPECT_EQ(j["success"], false);
}

TEST(MsgsJsonTest, ControllerStatus) {
  ControllerStatus m{};
  m.header = MakeHeader();
  m.phase = ssg_msgs_CONTROLLER_ABORTED;
  const std::string reason = "wrench_timeout", detail = "no wrench for 0.051 s";
  Borrow(m.reason, reason);
  Borrow(m.detail, detail);
  m.command_stamp_ns = 42;
  m.force_setpoint_n = 1.0;
  m.normal_force_n = 0.98;
  m.height_m = kNaN;
  m.table_contact = true;
  m.missed_deadlines = 3;
  m.wrench_age_s = 0.051;

  const json j = Print(m);
  ExpectHeader(j.at("header"));
  EXPECT_EQ(j.size(), 18u) << j;
  EXPECT_EQ(j.at("phase"), "ABORTED");
  EXPECT_EQ(j.at("reason"), reason);
  EXPECT_EQ(j.at("detail"), detail);
  EXPECT_EQ(j.at("rejection"), "");
  EXPECT_EQ(j.at("command_stamp_ns").get<int64_t>(), 42);
  EXPECT_NEAR(j.at("normal_force_n").get<double>(), 0.98, kTol);
  EXPECT_TRUE(j.at("height_m").is_null());
  EXPECT_EQ(j.at("table_contact"), true);
  EXPECT_EQ(j.at("close_sent"), false);
  EXPECT_EQ(j.at("missed_deadlines").get<uint64_t>(), 3u);
  EXPECT_NEAR(j.at("wrench_age_s").get<double>(), 0.051, kTol);
}

TEST(MsgsJsonTest, ControllerEnumNames) {
  EXPECT_STREQ(ToString(ssg_msgs_CONTROLLER_WAITING), "WAITING");
  EXPECT_STREQ(ToString(ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE), "POST_CONTACT_SLIDE");
  EXPECT_STREQ(ToString(ssg_msgs_CONTROLLER_ABORTED), "ABORTED");
  EXPECT_STREQ(ToString(ssg_msgs_CONTROLLER_CMD_HOLD), "HOLD");
  EXPECT_STREQ(ToString(ssg_msgs_CONTROLLER_CMD_ABORT), "ABORT");
}

TEST(MsgsJsonTest, NullStringsPrintEmpty) {
  TaskStatus m{};  // header.frame_id and detail are null
  const json j = Print(m);
  EXPECT_EQ(j.at("header").at("frame_id"), "");
  EXPECT_EQ(j.at("detail"), "");
}

TEST(MsgsJsonTest, InvalidUtf8DoesNotThrow) {
  TaskStatus m{};
  const std::string detail = "bad \xff byte";
  Borrow(m.detail, detail);
  const json j = Print(m);
  EXPECT_TRUE(j.at("detail").is_string());
}

TEST(MsgsJsonTest, NonFiniteDoublesPrintNull) {
  Wrench m{};
  m.force_n = {kNaN, std::numeric_limits<double>::infinity(), 1.0};
  std::vector<double> position = {-std::numeric_limits<double>::infinity(), 2.0};
  JointState js{};
  Borrow(js.position_rad, position);

  const json w = Print(m);  // parse() itself fails on invalid JSON
  EXPECT_TRUE(w.at("force_n").at("x").is_null());
  EXPECT_TRUE(w.at("force_n").at("y").is_null());
  EXPECT_NEAR(w.at("force_n").at("z").get<double>(), 1.0, kTol);
  const json j = Print(js);
  EXPECT_TRUE(j.at("position_rad")[0].is_null());
  EXPECT_NEAR(j.at("position_rad")[1].get<double>(), 2.0, kTol);
}

TEST(MsgsJsonTest, UnknownEnumValueKeepsNumber) {
  GripperCommand m{};
  // 3 is within the enum's value range (two bits) but names no enumerator.
  m.command = static_cast<GripperCommandType>(3);
  EXPECT_STREQ(ToString(m.command), "UNKNOWN");
  EXPECT_EQ(Print(m).at("command"), "UNKNOWN(3)");
}

TEST(MsgsJsonTest, EnumNames) {
  EXPECT_STREQ(ToString(ssg_msgs_GRIPPER_OPEN), "OPEN");
  EXPECT_STREQ(ToString(ssg_msgs_GRIPPER_HOLD), "HOLD");
  EXPECT_STREQ(ToString(ssg_msgs_GRIPPER_FULL_EXTENDED), "FULL_EXTENDED");
  EXPECT_STREQ(ToString(ssg_msgs_GRIPPER_FAULT), "FAULT");
  EXPECT_STREQ(ToString(ssg_msgs_TASK_IDLE), "IDLE");
  EXPECT_STREQ(ToString(ssg_msgs_TASK_FAILED), "FAILED");
}

TEST(TypeRegistryTest, MsgsTypesAreRegisteredUnderTheirDescriptorNames) {
  const std::set<std::string> expected = {
      "ssg::msgs::PoseStamped",     "ssg::msgs::PointCloud",
      "ssg::msgs::DetectedObjects", "ssg::msgs::GraspConfiguration",
      "ssg::msgs::JointState",      "ssg::msgs::JointTrajectory",
      "ssg::msgs::Wrench",          "ssg::msgs::Twist",
      "ssg::msgs::GripperCommand",  "ssg::msgs::GripperMotorStatus",
      "ssg::msgs::TaskStatus",      "ssg::msgs::ServoCommand",
      "ssg::msgs::ServoStatus",     "ssg::msgs::ObjectStates",
      // Controller.
      "ssg::msgs::ControllerCommand", "ssg::msgs::ControllerStatus",
      // Task.
      "ssg::msgs::TaskOutcome"};
  const std::vector<std::string> names = Registry().Names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), expected);
  for (const std::string& name : names) {
    const MessageTypeInfo* info = Registry().Find(name);
    ASSERT_NE(info, nullptr) << name;
    ASSERT_NE(info->descriptor, nullptr) << name;
    EXPECT_EQ(name, info->descriptor->m_typename);
    EXPECT_TRUE(info->to_json) << name;
  }
}

template <typename T>
void ExpectTraitsMatchRegistry() {
  const dds_topic_descriptor_t* desc = ssg::dds::MessageTraits<T>::descriptor();
  const MessageTypeInfo* info = Registry().Find(desc->m_typename);
  ASSERT_NE(info, nullptr) << desc->m_typename;
  EXPECT_EQ(info->descriptor, desc) << desc->m_typename;
}

TEST(TypeRegistryTest, RegistryDescriptorsAreTheTraitsDescriptors) {
  ExpectTraitsMatchRegistry<PoseStamped>();
  ExpectTraitsMatchRegistry<PointCloud>();
  ExpectTraitsMatchRegistry<DetectedObjects>();
  ExpectTraitsMatchRegistry<GraspConfiguration>();
  ExpectTraitsMatchRegistry<JointState>();
  ExpectTraitsMatchRegistry<JointTrajectory>();
  ExpectTraitsMatchRegistry<Wrench>();
  ExpectTraitsMatchRegistry<Twist>();
  ExpectTraitsMatchRegistry<GripperCommand>();
  ExpectTraitsMatchRegistry<GripperMotorStatus>();
  ExpectTraitsMatchRegistry<TaskStatus>();
  ExpectTraitsMatchRegistry<ServoCommand>();
  ExpectTraitsMatchRegistry<ServoStatus>();
  ExpectTraitsMatchRegistry<ObjectStates>();
  ExpectTraitsMatchRegistry<ControllerCommand>();
  ExpectTraitsMatchRegistry<ControllerStatus>();
  ExpectTraitsMatchRegistry<TaskOutcome>();
  EXPECT_EQ(ssg::dds::MessageTraits<Wrench>::descriptor(), &ssg_msgs_Wrench_desc);
}

TEST(TypeRegistryTest, UnknownTypeIsNull) {
  EXPECT_EQ(Registry().Find("ssg::msgs::NoSuchType"), nullptr);
  EXPECT_EQ(Registry().Find(""), nullptr);
  EXPECT_EQ(Registry().Find("ssg_msgs_Wrench"), nullptr);  // the C name is not the key
  EXPECT_EQ(TypeRegistry::Global().Find("ssg::msgs::NoSuchType"), nullptr);
}

TEST(TypeRegistryTest, RegisteringTwiceIsHarmless) {
  TypeRegistry registry;
  RegisterTypes(registry);
  const MessageTypeInfo* first = registry.Find("ssg::msgs::Wrench");
  RegisterTypes(registry);
  EXPECT_EQ(registry.Find("ssg::msgs::Wrench"), first);
  EXPECT_EQ(registry.Names().size(), 17u);  // 14 + the controller's 2 + the task's outcome
}

TEST(TypeRegistryTest, ConflictingDefinitionThrows) {
  TypeRegistry registry;
  RegisterTypes(registry);
  // Same type name, another layout: what a library built on a stale IDL would add.
  MessageTypeInfo info;
  dds_topic_descriptor_t fake = ssg_msgs_GripperCommand_desc;
  fake.m_typename = ssg_msgs_Wrench_desc.m_typename;
  info.descriptor = &fake;
  info.to_json = [](const void*, bool) { return std::string("{}"); };
  EXPECT_THROW(registry.Add(info), ssg::Error);
  EXPECT_EQ(registry.Find("ssg::msgs::Wrench")->descriptor, &ssg_msgs_Wrench_desc);
}

TEST(TypeRegistryTest, AddRejectsIncompleteInfo) {
  TypeRegistry registry;
  EXPECT_THROW(registry.Add(MessageTypeInfo{}), ssg::Error);
  MessageTypeInfo no_printer;
  no_printer.descriptor = &ssg_msgs_Wrench_desc;
  EXPECT_THROW(registry.Add(no_printer), ssg::Error);
  EXPECT_TRUE(registry.Names().empty());
}

TEST(TypeRegistryTest, GlobalHasCoreTypes) {
  const TypeRegistry& global = TypeRegistry::Global();
  for (const char* name : {"ssg::core::Header", "ssg::core::Clock", "ssg::core::Blob"}) {
    const MessageTypeInfo* info = global.Find(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_STREQ(info->descriptor->m_typename, name);
  }
  for (const std::string& name : global.Names()) {
    EXPECT_EQ(name, global.Find(name)->descriptor->m_typename);
  }
}

TEST(TypeRegistryTest, GlobalTakesMsgsTypes) {
  RegisterTypes(TypeRegistry::Global());
  EXPECT_NE(TypeRegistry::Global().Find("ssg::msgs::Wrench"), nullptr);
  EXPECT_NE(TypeRegistry::Global().Find("ssg::core::Blob"), nullptr);
}

TEST(CoreJsonTest, HeaderAndClock) {
  const TypeRegistry& global = TypeRegistry::Global();
  const ssg_core_Header h = MakeHeader();
  ExpectHeader(json::parse(global.Find("ssg::core::Header")->to_json(&h, false)));

  ssg_core_Clock c{};
  c.sim_time_ns = 12'345'678'901;
  c.step = std::numeric_limits<uint64_t>::max();
  const json j = json::parse(global.Find("ssg::core::Clock")->to_json(&c, false));
  EXPECT_EQ(j.at("sim_time_ns").get<int64_t>(), 12'345'678'901);
  EXPECT_EQ(j.at("step").get<uint64_t>(), std::numeric_limits<uint64_t>::max());
}

TEST(CoreJsonTest, BlobSummaryAndFull) {
  std::vector<uint8_t> data = {0, 1, 127, 128, 255};
  ssg_core_Blob b{};
  b.header = MakeHeader();
  Borrow(b.data, data);
  const MessageTypeInfo* info = TypeRegistry::Global().Find("ssg::core::Blob");
  ASSERT_NE(info, nullptr);

  const json summary = json::parse(info->to_json(&b, false));
  ExpectHeader(summary.at("header"));
  EXPECT_EQ(summary.at("size").get<uint32_t>(), 5u);
  EXPECT_FALSE(summary.contains("data"));

  const json full = json::parse(info->to_json(&b, true));
  EXPECT_EQ(full.at("size").get<uint32_t>(), 5u);
  EXPECT_EQ(full.at("data"), json({0, 1, 127, 128, 255}));
}

}  // namespace
}  // namespace ssg::msgs
