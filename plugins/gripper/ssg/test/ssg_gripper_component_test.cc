#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/gripper/ideal_servo_backend.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::gripper {
namespace {

using ::ssg::test_support::MakePlugin;
using ::ssg::test_support::TestDomain;
using ::ssg::test_support::UniqueTopic;

std::unique_ptr<Component> Make() { return MakePlugin(SSG_GRIPPER_PLUGIN, "ssg.gripper.ssg"); }

// Publishes `commands[i]` at `times_s[i]` after its reader matched.
class CommandSource final : public Component {
 public:
  CommandSource(std::vector<double> times_s, std::vector<int> commands)
      : times_s_(std::move(times_s)), commands_(std::move(commands)) {
    out_ = &DeclareOutput<ssg_msgs_GripperCommand>("out", Qos::Reliable(10));
    DeclarePeriodic("publish", 100.0, [this] { Tick(); });
  }

 private:
  void Tick() {
    if (out_->matched_readers() < 1) return;
    if (start_ns_ < 0) start_ns_ = NowNs();
    const double t = (NowNs() - start_ns_) * 1e-9;
    while (next_ < commands_.size() && t >= times_s_[next_]) {
      ssg_msgs_GripperCommand m{};
      dds::Borrow(m.header.frame_id, frame_);
      m.command = static_cast<ssg_msgs_GripperCommandType>(commands_[next_]);
      out_->Publish(m);
      ++next_;
    }
  }
  Output<ssg_msgs_GripperCommand>* out_;
  std::vector<double> times_s_;
  std::vector<int> commands_;
  size_t next_ = 0;
  int64_t start_ns_ = -1;
  std::string frame_;
};

struct Status {
  ssg_msgs_GripperState state;
  double finger_rad, finger_nm, scoop_rad, scoop_nm;
};

// Collects statuses; stops the process once READY_TO_BE_EXTENDED was seen and then
// FULL_EXTENDED with both motors back at 0.
class StatusSink final : public Component {
 public:
  StatusSink() {
    DeclareInput<ssg_msgs_GripperMotorStatus>(
        "in", Qos::Reliable(10), [this](const ssg_msgs_GripperMotorStatus& m, const SampleInfo&) {
          got.push_back({m.state, m.finger_position_rad, m.finger_torque_nm, m.scoop_position_rad,
                         m.scoop_torque_nm});
          if (m.state == ssg_msgs_GRIPPER_READY_TO_BE_EXTENDED) ready_seen_ = true;
          if (ready_seen_ && m.state == ssg_msgs_GRIPPER_FULL_EXTENDED &&
              m.finger_position_rad < 0.05 && m.scoop_position_rad < 0.05) {
            RequestShutdown(0, "closed and opened again");
          }
        });
  }
  std::vector<Status> got;

 private:
  bool ready_seen_ = false;
};

TEST(SsgGripperPluginTest, IsAGripperWithDocumentedParameters) {
  const auto& d = test_support::LoaderFor(SSG_GRIPPER_PLUGIN).Find("ssg.gripper.ssg");
  EXPECT_EQ(d.kind, PluginKind::kGripper);
  auto c = Make();
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("contact_torque_nm"), 1.4);
  EXPECT_EQ(c->parameters().GetString("backend"), "ideal");
  EXPECT_THROW(c->mutable_parameters().Set("backend", std::string("dynamixel")), ParameterError);
  EXPECT_THROW(c->mutable_parameters().Set("max_torque_nm", 5.0), ParameterError);
  ASSERT_NE(c->FindPort("command"), nullptr);
  ASSERT_NE(c->FindPort("status"), nullptr);
}

TEST(SsgGripperPluginTest, InconsistentThresholdsFailConfigureWithAClearMessage) {
  auto c = Make();
  c->mutable_parameters().Set("contact_torque_nm", 2.5);  // above the flexing limit 2.0
  try {
    c->Configure();
    FAIL() << "configured with contact above the flexing torque limit";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_torque_nm"), std::string::npos) << e.what();
  }
}

// Tests the bad-command path without transport: an enumerator the plugin does not know
// (a newer writer's) is logged and ignored; a known one still works after it. Not over
// DDS: a Cyclone writer refuses to serialise an out-of-range enum ("Bad Parameter"),
// so the sample is handed to the port as the executor would hand it.
TEST(SsgGripperPluginTest, UnknownCommandIsIgnoredWithoutCrashing) {
  auto c = Make();
  c->Configure();
  auto* in = dynamic_cast<InputBase*>(c->FindPort("command"));
  ASSERT_NE(in, nullptr);
  ssg_msgs_GripperCommand m{};
  m.command = static_cast<ssg_msgs_GripperCommandType>(42);
  EXPECT_NO_THROW(in->Dispatch(&m, SampleInfo{0, 0}));
  m.command = ssg_msgs_GRIPPER_CLOSE;
  EXPECT_NO_THROW(in->Dispatch(&m, SampleInfo{0, 0}));
  EXPECT_EQ(in->received(), 2u);
}

// Runs `plugin` (its command and status ports on `tag`-ed topics) in an executor as a
// deployment runs it, with a source sending CLOSE at 0.1 s and OPEN at 2.5 s, and
// `extra` (a stand-in peer, may be null); returns the statuses the sink collected.
std::vector<Status> RunCloseThenOpen(std::unique_ptr<Component> plugin, const std::string& tag,
                                     std::unique_ptr<Component> extra = nullptr) {
  Executor::Options o;
  o.process_name = "test";
  o.domain_id = TestDomain();
  o.run_for_s = 10.0;
  Executor ex(o);
  plugin->mutable_parameters().Set("status_rate_hz", 100.0);
  plugin->FindPort("command")->set_topic(UniqueTopic("cmd_gripper" + tag));
  plugin->FindPort("status")->set_topic(UniqueTopic("motor_status" + tag));
  auto src = std::make_unique<CommandSource>(
      std::vector<double>{0.1, 2.5},
      std::vector<int>{ssg_msgs_GRIPPER_CLOSE, ssg_msgs_GRIPPER_OPEN});
  src->FindPort("out")->set_topic(UniqueTopic("cmd_gripper" + tag));
  auto sink = std::make_unique<StatusSink>();
  sink->FindPort("in")->set_topic(UniqueTopic("motor_status" + tag));
  StatusSink* s = sink.get();
  if (extra) ex.Add(std::move(extra), "peer", "test.peer");
  ex.Add(std::move(src), "source", "test.command_source");
  ex.Add(std::move(plugin), "gripper", "ssg.gripper.ssg");
  ex.Add(std::move(sink), "sink", "test.status_sink");
  EXPECT_EQ(ex.Run(), 0);
  for (const auto& st : ex.stats()) EXPECT_FALSE(st.failed) << st.name << ": " << st.failure;
  return s->got;
}

// The distinct states in the order they were published.
std::vector<ssg_msgs_GripperState> States(const std::vector<Status>& got) {
  std::vector<ssg_msgs_GripperState> seq;
  for (const auto& st : got)
    if (seq.empty() || seq.back() != st.state) seq.push_back(st.state);
  return seq;
}

const std::vector<ssg_msgs_GripperState> kCloseOnObjectThenOpen = {
    ssg_msgs_GRIPPER_FULL_EXTENDED, ssg_msgs_GRIPPER_FLEXING, ssg_msgs_GRIPPER_CONTACT,
    ssg_msgs_GRIPPER_READY_TO_BE_EXTENDED, ssg_msgs_GRIPPER_FULL_EXTENDED};

// Tests the plugin over DDS, in an executor as a deployment runs it: CLOSE on an object (ideal
// backend with an obstacle), then OPEN. The status goes FULL_EXTENDED -> FLEXING -> CONTACT ->
// READY_TO_BE_EXTENDED -> FULL_EXTENDED.
TEST(SsgGripperPluginTest, ClosesOnAnObjectAndOpensOverDds) {
  auto plugin = Make();
  plugin->mutable_parameters().Set("ideal_obstacle_rad", 1.5);
  const std::vector<Status> got = RunCloseThenOpen(std::move(plugin), "");
  EXPECT_EQ(States(got), kCloseOnObjectThenOpen);
  double max_finger_nm = 0, max_scoop_rad = 0;
  for (const auto& st : got) {
    max_finger_nm = std::max(max_finger_nm, st.finger_nm);
    max_scoop_rad = std::max(max_scoop_rad, st.scoop_rad);
    if (st.state == ssg_msgs_GRIPPER_CONTACT) EXPECT_GT(st.finger_nm, 1.4);
  }
  EXPECT_NEAR(max_finger_nm, 2.6, 0.06);  // closed on the maximum torque
  EXPECT_NEAR(max_scoop_rad, 2.5, 0.06);  // the scoop wound before the OPEN at 2.5 s
  ASSERT_FALSE(got.empty());
  EXPECT_LT(got.back().finger_rad, 0.05);
}

// Servos on the bus: reads ServoCommand, runs an IdealServoBackend with an object at
// 1.5 rad on the finger, publishes ServoStatus. Stands in for the simulator.
class BusServos final : public Component {
 public:
  explicit BusServos(int* commands) : commands_(commands) {
    servos_.set_obstacle(Motor::kFinger, IdealServoBackend::Obstacle{1.5, 2.0});
    DeclareInput<ssg_msgs_ServoCommand>(
        "command", Qos::Reliable(10), [this](const ssg_msgs_ServoCommand& c, const SampleInfo&) {
          ++*commands_;
          servos_.SetGoalPosition(Motor::kFinger, c.finger_goal_rad);
          servos_.SetTorqueLimit(Motor::kFinger, c.finger_torque_limit_nm);
          servos_.SetGoalPosition(Motor::kScoop, c.scoop_goal_rad);
          servos_.SetTorqueLimit(Motor::kScoop, c.scoop_torque_limit_nm);
        });
    out_ = &DeclareOutput<ssg_msgs_ServoStatus>("status", Qos::Reliable(10));
    DeclarePeriodic("servo", 200.0, [this] {
      servos_.Update(0.005);
      ssg_msgs_ServoStatus s{};
      dds::Borrow(s.header.frame_id, frame_);
      s.finger_position_rad = servos_.PresentPosition(Motor::kFinger);
      s.finger_load_nm = servos_.PresentLoad(Motor::kFinger);
      s.scoop_position_rad = servos_.PresentPosition(Motor::kScoop);
      s.scoop_load_nm = servos_.PresentLoad(Motor::kScoop);
      out_->Publish(s);
    });
  }

 private:
  int* commands_;  // outlives the component (the executor destroys it)
  IdealServoBackend servos_;
  Output<ssg_msgs_ServoStatus>* out_;
  std::string frame_;
};

// The `topics` backend: the same close-on-an-object sequence with the servos on the bus.
TEST(SsgGripperPluginTest, TopicsBackendDrivesServosOnTheBus) {
  auto plugin = Make();
  plugin->mutable_parameters().Set("backend", std::string("topics"));
  plugin->FindPort("servo_command")->set_topic(UniqueTopic("servo_command_t"));
  plugin->FindPort("servo_status")->set_topic(UniqueTopic("servo_status_t"));
  int commands = 0;
  auto servos = std::make_unique<BusServos>(&commands);
  servos->FindPort("command")->set_topic(UniqueTopic("servo_command_t"));
  servos->FindPort("status")->set_topic(UniqueTopic("servo_status_t"));
  const std::vector<Status> got = RunCloseThenOpen(std::move(plugin), "_t", std::move(servos));
  EXPECT_EQ(States(got), kCloseOnObjectThenOpen);
  EXPECT_GT(commands, 100);  // one per control cycle
  double max_finger_nm = 0;
  for (const auto& st : got) max_finger_nm = std::max(max_finger_nm, st.finger_nm);
  EXPECT_NEAR(max_finger_nm, 2.6, 0.06);
}

}  // namespace
}  // namespace ssg::gripper
