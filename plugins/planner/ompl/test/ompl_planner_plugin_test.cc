// The plugin loaded from its real .so. All but one test run it in a ComponentHarness
// (no DDS, no executor thread, no timeout: the planner answers in the Feed call);
// CarryStartsAtTheNamedJointStateInAnyOrder runs it in an executor on the test's DDS
// domain, with all six ports on the bus.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ssg/arm/pre_grasp.h"
#include "ssg/arm/scene.h"
#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/component_harness.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg {
namespace {

using test_support::ComponentHarness;
using test_support::TestDomain;
using test_support::UniqueTopic;

constexpr const char* kPlannerId = "ssg.planner.ompl";

// The arm's joint state a test sends.
struct JointStateSample {
  std::vector<double> position_rad;
  std::vector<std::string> names;  ///< empty: in the model's joint order
};

// The messages of one request: a detection with `box` as object 7, the configuration
// `config` for it, a joint state and TASK_RETURNING. They borrow this object's storage.
class Request {
 public:
  Request(const arm::ObjectBox& box, std::string config, JointStateSample joint_state = {})
      : config_(std::move(config)), joint_state_(std::move(joint_state)) {
    box_.id = 7;
    const Eigen::Quaterniond q(box.X_base_object.linear());
    const Eigen::Vector3d p = box.X_base_object.translation();
    box_.pose.position_m = {p.x(), p.y(), p.z()};
    box_.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    box_.w_m = box.size_m.x();
    box_.l_m = box.size_m.y();
    box_.h_m = box.size_m.z();
    for (const std::string& n : joint_state_.names) names_.push_back(const_cast<char*>(n.c_str()));
  }
  Request(const Request&) = delete;
  Request& operator=(const Request&) = delete;

  ssg_msgs_DetectedObjects Objects() {
    ssg_msgs_DetectedObjects d{};
    dds::Borrow(d.header.frame_id, frame_);
    dds::Borrow(d.objects, &box_, 1);
    return d;
  }
  ssg_msgs_GraspConfiguration Configuration() {
    ssg_msgs_GraspConfiguration c{};
    dds::Borrow(c.header.frame_id, frame_);
    c.object_id = 7;
    dds::Borrow(c.name, config_);
    return c;
  }
  ssg_msgs_JointState JointState() {
    ssg_msgs_JointState js{};
    dds::Borrow(js.position_rad, joint_state_.position_rad);
    dds::Borrow(js.name, names_);
    return js;
  }
  static ssg_msgs_TaskStatus Returning() {
    ssg_msgs_TaskStatus t{};
    t.state = ssg_msgs_TASK_RETURNING;
    return t;
  }

 private:
  std::string config_;
  JointStateSample joint_state_;
  std::vector<char*> names_;
  std::string frame_ = "base";
  ssg_msgs_OrientedBox box_{};
};

struct Received {
  std::vector<std::vector<double>> positions, velocities;
  std::vector<int64_t> times_ns;
  std::vector<std::string> joint_names;
  std::vector<std::vector<double>> first_positions;  ///< of each trajectory
  int state = -1;
  std::string detail;
  std::vector<std::string> details;  ///< of each status

  void Add(const ssg_msgs_JointTrajectory& m) {
    for (uint32_t i = 0; i < m.joint_names._length; ++i)
      joint_names.push_back(m.joint_names._buffer[i]);
    for (uint32_t k = 0; k < m.points._length; ++k) {
      const auto& p = m.points._buffer[k];
      positions.emplace_back(p.position_rad._buffer,
                             p.position_rad._buffer + p.position_rad._length);
      velocities.emplace_back(p.velocity_radps._buffer,
                              p.velocity_radps._buffer + p.velocity_radps._length);
      times_ns.push_back(p.time_from_start_ns);
      if (k == 0) first_positions.push_back(positions.back());
    }
  }
  void Add(const ssg_msgs_TaskStatus& m) {
    state = m.state;
    detail = m.detail;
    details.push_back(m.detail);
  }
};

// The planner in a harness, its outputs collected into `r`, started.
std::unique_ptr<ComponentHarness> StartPlanner(Received* r) {
  auto h = std::make_unique<ComponentHarness>(SSG_OMPL_PLUGIN, kPlannerId);
  h->OnOutput<ssg_msgs_JointTrajectory>("trajectory",
                                        [r](const ssg_msgs_JointTrajectory& m) { r->Add(m); });
  h->OnOutput<ssg_msgs_TaskStatus>("status", [r](const ssg_msgs_TaskStatus& m) { r->Add(m); });
  h->Start();
  return h;
}

// Plans home -> pre-grasp (the detection, then the configuration) in a harness.
void PlanPreGrasp(const arm::ObjectBox& box, const std::string& config, Received* r) {
  Request req(box, config);
  auto h = StartPlanner(r);
  h->Feed("objects", req.Objects());
  h->Feed("configuration", req.Configuration());
}

// Plans home -> pre-grasp and then the carry to q_final from `joint_state`, in a
// harness: the joint state, the detection, the configuration, then TASK_RETURNING.
void PlanPreGraspAndCarry(const arm::ObjectBox& box, const std::string& config,
                          JointStateSample joint_state, Received* r) {
  Request req(box, config, std::move(joint_state));
  auto h = StartPlanner(r);
  h->Feed("joint_states", req.JointState());
  h->Feed("objects", req.Objects());
  h->Feed("configuration", req.Configuration());
  h->Feed("task_status", Request::Returning());
}

// Over DDS: publishes the joint state at every tick and the detection, then the
// configuration, once the planner listens; after the pre-grasp's status, TASK_RETURNING.
class Requester final : public Component {
 public:
  Requester(const arm::ObjectBox& box, std::string config, JointStateSample joint_state)
      : request_(box, std::move(config), std::move(joint_state)) {
    objects_ = &DeclareOutput<ssg_msgs_DetectedObjects>("objects", Qos::Reliable(4));
    configuration_ = &DeclareOutput<ssg_msgs_GraspConfiguration>("configuration", Qos::Reliable(4));
    joints_ = &DeclareOutput<ssg_msgs_JointState>("joint_states", Qos::Sensor());
    task_status_ = &DeclareOutput<ssg_msgs_TaskStatus>("task_status", Qos::Reliable(16));
    DeclareInput<ssg_msgs_TaskStatus>(
        "status", Qos::Reliable(16),
        [this](const ssg_msgs_TaskStatus&, const SampleInfo&) { ++statuses_; });
    DeclarePeriodic("tick", 20.0, [this] { Tick(); });
  }

 private:
  void Tick() {
    ssg_msgs_JointState js = request_.JointState();
    joints_->Publish(js);
    if (statuses_ == 1 && !returning_sent_) {
      ssg_msgs_TaskStatus returning = Request::Returning();
      task_status_->Publish(returning);
      returning_sent_ = true;
    }
    if (sent_ || objects_->matched_readers() == 0 || configuration_->matched_readers() == 0) return;
    ssg_msgs_DetectedObjects objects = request_.Objects();
    objects_->Publish(objects);
    objects_->WaitForAcks(2.0);
    ssg_msgs_GraspConfiguration configuration = request_.Configuration();
    configuration_->Publish(configuration);
    sent_ = true;
  }
  Request request_;
  Output<ssg_msgs_DetectedObjects>* objects_;
  Output<ssg_msgs_GraspConfiguration>* configuration_;
  Output<ssg_msgs_JointState>* joints_;
  Output<ssg_msgs_TaskStatus>* task_status_;
  int statuses_ = 0;
  bool sent_ = false;
  bool returning_sent_ = false;
};

// Over DDS: collects the planner's trajectories and stops the run after `statuses`.
class Collector final : public Component {
 public:
  Collector(Received* r, int statuses) {
    DeclareInput<ssg_msgs_JointTrajectory>(
        "trajectory", Qos::Reliable(4),
        [r](const ssg_msgs_JointTrajectory& m, const SampleInfo&) { r->Add(m); });
    DeclareInput<ssg_msgs_TaskStatus>(
        "status", Qos::Reliable(16),
        [this, r, statuses](const ssg_msgs_TaskStatus& m, const SampleInfo&) {
          r->Add(m);
          if (static_cast<int>(r->details.size()) >= statuses)
            RequestShutdown(0, "statuses received");
        });
  }
};

// Runs requester -> planner -> collector over DDS until the pre-grasp's and the carry's
// statuses arrived (0), or for at most 20 s.
int RunPlannerOverDds(const arm::ObjectBox& box, const std::string& config,
                      JointStateSample joint_state, Received* r) {
  Executor::Options o;
  o.domain_id = TestDomain();
  o.run_for_s = 20;
  Executor ex(o);
  auto req = std::make_unique<Requester>(box, config, std::move(joint_state));
  for (const char* port : {"objects", "configuration", "joint_states", "task_status", "status"})
    req->FindPort(port)->set_topic(UniqueTopic(port));
  auto col = std::make_unique<Collector>(r, 2);
  col->FindPort("trajectory")->set_topic(UniqueTopic("trajectory"));
  col->FindPort("status")->set_topic(UniqueTopic("status"));
  auto planner = test_support::MakePlugin(SSG_OMPL_PLUGIN, kPlannerId);
  for (const char* port :
       {"objects", "configuration", "trajectory", "status", "joint_states", "task_status"})
    planner->FindPort(port)->set_topic(UniqueTopic(port));
  ex.Add(std::move(col), "collector", "test.collector");
  ex.Add(std::move(planner), "planner", kPlannerId);
  ex.Add(std::move(req), "requester", "test.requester");
  return ex.Run();
}

// Tests home -> pre-grasp: the trajectory starts at q_home, ends where the hand is at
// the pre-grasp pose, and stays within half the velocity limits (default
// velocity_scale 0.5).
TEST(OmplPlannerPluginTest, PublishesTrajectoryToPreGrasp) {
  const arm::ObjectBox box = arm::ObjectOnTable(0.75, 0.1, 0.2, 0.05, 0.12, 0.05);
  Received r;
  PlanPreGrasp(box, "C1", &r);
  ASSERT_EQ(r.details.size(), 1u);
  ASSERT_EQ(r.state, ssg_msgs_TASK_PLANNING) << r.detail;
  ASSERT_EQ(r.first_positions.size(), 1u);
  ASSERT_GE(r.positions.size(), 2u);
  ASSERT_EQ(r.joint_names.size(), 7u);
  EXPECT_EQ(r.joint_names[0], "iiwa_joint_1");
  const arm::RobotModel model = arm::RobotModel::LoadDefault();
  const arm::JointVector first = Eigen::Map<const arm::JointVector>(r.positions.front().data());
  const arm::JointVector last = Eigen::Map<const arm::JointVector>(r.positions.back().data());
  EXPECT_LT((first - arm::HomePosition()).norm(), 1e-12);
  const arm::ApproachSide side = r.detail.find("opposite") != std::string::npos
                                     ? arm::ApproachSide::kOpposite
                                     : arm::ApproachSide::kPrimary;
  const Eigen::Isometry3d goal = arm::PreGraspPose(arm::ApproachAxis::kObjectX, box, side);
  EXPECT_LT((model.CalcHandPose(last).translation() - goal.translation()).norm(), 1e-4);
  const arm::JointVector vmax = model.velocity_limits() * 0.5;
  for (size_t k = 0; k < r.velocities.size(); ++k)
    for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(r.velocities[k][i]), vmax[i] * (1 + 1e-9));
  for (size_t k = 1; k < r.times_ns.size(); ++k) EXPECT_GT(r.times_ns[k], r.times_ns[k - 1]);
}

// Tests that an object out of reach is a typed failure on the status, not a hang.
TEST(OmplPlannerPluginTest, ReportsUnreachableObject) {
  const arm::ObjectBox box = arm::ObjectOnTable(1.9, 0.0, 0.0, 0.05, 0.12, 0.05);
  Received r;
  PlanPreGrasp(box, "C2", &r);
  ASSERT_EQ(r.details.size(), 1u);
  EXPECT_EQ(r.state, ssg_msgs_TASK_FAILED);
  EXPECT_EQ(r.detail.rfind("unreachable", 0), 0u) << r.detail;
  EXPECT_TRUE(r.positions.empty());
}

// A posture near q_home with a different offset on every joint, so that any mix-up of
// the joints shows.
arm::JointVector DistinctPosture() {
  return arm::HomePosition() +
         (arm::JointVector() << 0.10, -0.05, 0.15, 0.08, -0.12, 0.06, 0.20).finished();
}

// Tests over DDS, every port on the bus, that a named joint state is honoured by name:
// its positions come in a shuffled order, and the carry to q_final starts at the
// posture they name.
TEST(OmplPlannerPluginTest, CarryStartsAtTheNamedJointStateInAnyOrder) {
  const arm::RobotModel model = arm::RobotModel::LoadDefault();
  const arm::JointVector q = DistinctPosture();
  JointStateSample js;
  for (int i : {3, 0, 6, 1, 5, 2, 4}) {
    js.position_rad.push_back(q[i]);
    js.names.push_back(model.joints()[i].name);
  }
  const arm::ObjectBox box = arm::ObjectOnTable(0.75, 0.1, 0.2, 0.05, 0.12, 0.05);
  Received r;
  ASSERT_EQ(RunPlannerOverDds(box, "C1", js, &r), 0);
  ASSERT_EQ(r.details.size(), 2u);
  ASSERT_EQ(r.state, ssg_msgs_TASK_PLANNING) << r.detail;
  ASSERT_EQ(r.first_positions.size(), 2u);
  EXPECT_EQ(r.detail.find("no joint state"), std::string::npos) << r.detail;
  const arm::JointVector start = Eigen::Map<const arm::JointVector>(r.first_positions[1].data());
  EXPECT_LT((start - q).norm(), 1e-12) << "carry starts at " << start.transpose();
}

// Tests that a joint state with 6 positions for the 7 joints is refused: the carry
// plans from q_home and says so.
TEST(OmplPlannerPluginTest, JointStateWithAWrongCountIsRefused) {
  const arm::JointVector q = DistinctPosture();
  JointStateSample js;
  js.position_rad.assign(q.data(), q.data() + arm::kNumJoints - 1);
  const arm::ObjectBox box = arm::ObjectOnTable(0.75, 0.1, 0.2, 0.05, 0.12, 0.05);
  Received r;
  PlanPreGraspAndCarry(box, "C1", js, &r);
  ASSERT_EQ(r.details.size(), 2u);
  ASSERT_EQ(r.state, ssg_msgs_TASK_PLANNING) << r.detail;
  EXPECT_NE(r.detail.find("no joint state received: from q_home"), std::string::npos) << r.detail;
  ASSERT_EQ(r.first_positions.size(), 2u);
  const arm::JointVector start = Eigen::Map<const arm::JointVector>(r.first_positions[1].data());
  EXPECT_LT((start - arm::HomePosition()).norm(), 1e-12) << "carry starts at " << start.transpose();
}

}  // namespace
}  // namespace ssg
