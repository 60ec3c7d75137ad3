// Runs the real ssg.task.scoop_grasp .so in an executor against stand-ins for the
// segmenter + selector (a box and its configuration every 50 ms) and for the planner
// (answers every request with a failure word), and checks what reaches the bus.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ssg/framework/executor.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::task {
namespace {

using ::ssg::test_support::MakePlugin;
using ::ssg::test_support::TestDomain;
using ::ssg::test_support::UniqueTopic;

class FakePerception final : public Component {
 public:
  FakePerception() {
    objects_ = &DeclareOutput<ssg_msgs_DetectedObjects>("objects", Qos::Reliable(10));
    config_ = &DeclareOutput<ssg_msgs_GraspConfiguration>("config", Qos::Reliable(10));
    DeclarePeriodic("tick", 20.0, [this] {
      const int64_t now = NowNs();
      ssg_msgs_OrientedBox box{};
      box.id = 4;
      box.pose.position_m = {0.6, 0.1, 0.01};
      box.pose.orientation = {0, 0, 0, 1};
      box.w_m = box.l_m = box.h_m = 0.06;
      ssg_msgs_DetectedObjects d{};
      d.header.stamp_ns = now;
      dds::Borrow(d.header.frame_id, frame_);
      dds::Borrow(d.objects, &box, 1);
      objects_->Publish(d);
      ssg_msgs_GraspConfiguration c{};
      c.header.stamp_ns = now;
      dds::Borrow(c.header.frame_id, frame_);
      c.object_id = 4;
      c.name = const_cast<char*>("C1");
      config_->Publish(c);
    });
  }

 private:
  Output<ssg_msgs_DetectedObjects>* objects_;
  Output<ssg_msgs_GraspConfiguration>* config_;
  std::string frame_ = "base";
};

class FakePlanner final : public Component {
 public:
  FakePlanner() {
    status_ = &DeclareOutput<ssg_msgs_TaskStatus>("status", Qos::Reliable(10));
    DeclareInput<ssg_msgs_GraspConfiguration>(
        "request", Qos::Reliable(10), [this](const ssg_msgs_GraspConfiguration& m, const SampleInfo&) {
          ++requests;
          requested_name = m.name ? m.name : "";
          ssg_msgs_TaskStatus s{};
          s.state = ssg_msgs_TASK_FAILED;
          dds::Borrow(s.header.frame_id, frame_);
          const std::string detail = "unreachable: pre-grasp 1.9 m from the base";
          dds::Borrow(s.detail, detail);
          status_->Publish(s);
        });
  }
  int requests = 0;
  std::string requested_name;

 private:
  Output<ssg_msgs_TaskStatus>* status_;
  std::string frame_ = "base";
};

class OutcomeSink final : public Component {
 public:
  OutcomeSink() {
    DeclareInput<ssg_msgs_TaskOutcome>(
        "outcome", Qos::Latched(), [this](const ssg_msgs_TaskOutcome& m, const SampleInfo&) {
          got = true;
          success = m.success;
          failure = m.failure ? m.failure : "";
          attempts = m.attempts;
          config = m.config ? m.config : "";
          RequestShutdown(0, "outcome");
        });
    DeclareInput<ssg_msgs_TaskStatus>(
        "status", Qos::Reliable(50), [this](const ssg_msgs_TaskStatus& m, const SampleInfo&) {
          states.push_back(m.state);
        });
  }
  bool got = false, success = true;
  std::string failure, config;
  uint32_t attempts = 0;
  std::vector<ssg_msgs_TaskState> states;
};

TEST(ScoopGraspPluginTest, UnreachableTargetEndsInATypedFailureAfterEveryAttempt) {
  Executor::Options o;
  o.process_name = "test";
  o.domain_id = TestDomain();
  o.run_for_s = 20.0;
  Executor ex(o);
  auto task = MakePlugin(SSG_TASK_PLUGIN, "ssg.task.scoop_grasp");
  auto& ps = task->mutable_parameters();
  ps.Set("start_delay_s", 0.3);
  ps.Set("max_attempts", int64_t{2});
  ps.Set("finger_settle_s", 0.0);
  std::map<std::string, std::string> topics = {
      {"objects", "objects"},           {"config", "config"},
      {"plan_request", "plan_request"}, {"planner_status", "planner_status"},
      {"task_status", "task_status"},   {"outcome", "outcome"}};
  for (const auto& [port, topic] : topics) task->FindPort(port)->set_topic(UniqueTopic(topic));
  auto perception = std::make_unique<FakePerception>();
  perception->FindPort("objects")->set_topic(UniqueTopic("objects"));
  perception->FindPort("config")->set_topic(UniqueTopic("config"));
  auto planner = std::make_unique<FakePlanner>();
  planner->FindPort("request")->set_topic(UniqueTopic("plan_request"));
  planner->FindPort("status")->set_topic(UniqueTopic("planner_status"));
  auto sink = std::make_unique<OutcomeSink>();
  sink->FindPort("outcome")->set_topic(UniqueTopic("outcome"));
  sink->FindPort("status")->set_topic(UniqueTopic("task_status"));
  FakePlanner* p = planner.get();
  OutcomeSink* s = sink.get();
  ex.Add(std::move(perception), "perception", "test.perception");
  ex.Add(std::move(planner), "planner", "test.planner");
  ex.Add(std::move(task), "task", "ssg.task.scoop_grasp");
  ex.Add(std::move(sink), "sink", "test.sink");
  ASSERT_EQ(ex.Run(), 0);
  for (const auto& st : ex.stats()) EXPECT_FALSE(st.failed) << st.name << ": " << st.failure;
  ASSERT_TRUE(s->got) << "no outcome within 20 s";
  EXPECT_FALSE(s->success);
  EXPECT_EQ(s->failure, "unreachable");
  EXPECT_EQ(s->attempts, 2u);
  EXPECT_EQ(s->config, "C1");
  EXPECT_EQ(p->requests, 2);
  EXPECT_EQ(p->requested_name, "C1");
  ASSERT_FALSE(s->states.empty());
  EXPECT_EQ(s->states.front(), ssg_msgs_TASK_DETECTING);
  EXPECT_EQ(s->states.back(), ssg_msgs_TASK_FAILED);
  // Never asked the planner for the way to q_final: no TASK_RETURNING was published.
  for (auto st : s->states) EXPECT_NE(st, ssg_msgs_TASK_RETURNING);
}

TEST(ScoopGraspPluginTest, BadParameterIsRefusedByName) {
  auto task = MakePlugin(SSG_TASK_PLUGIN, "ssg.task.scoop_grasp");
  EXPECT_THROW(task->mutable_parameters().Set("max_attempts", int64_t{0}), ParameterError);
  task->mutable_parameters().Set("urdf_file", std::string("/nonexistent.urdf"));
  try {
    task->Configure();
    FAIL() << "configured with a missing URDF";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent.urdf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ssg::task
