// The controller plugin loaded from its .so and run in an ssg::Executor, as a
// deployment runs it, against a fake arm over DDS (controller_test_support.h). Most
// tests run on the simulation clock in lock-step (deterministic, faster than real
// time); one watchdog test runs on the wall clock at 1 kHz.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "controller_test_support.h"
#include "ssg/arm/scene.h"
#include "ssg/arm/time_parameterization.h"

namespace ssg::controller {
namespace {

using rig::FakeArm;
using rig::LockStepClock;
using rig::Sender;
using rig::StatusSink;
using ::ssg::test_support::MakePlugin;
using ::ssg::test_support::TestDomain;
using ::ssg::test_support::UniqueTopic;

constexpr const char* kId = "ssg.controller.hybrid_force_velocity";

std::unique_ptr<Component> MakeController() { return MakePlugin(SSG_CONTROLLER_PLUGIN, kId); }

/// One executor with the fake arm, the controller, senders and a status sink, wired on
/// topics of this test only.
class Harness {
 public:
  Harness(bool sim_clock, double run_for_s) : sim_(sim_clock) {
    Executor::Options o;
    o.process_name = "test";
    o.domain_id = TestDomain();
    o.clock = sim_clock ? Clock::Source::kSim : Clock::Source::kWall;
    o.run_for_s = run_for_s;
    ex_ = std::make_unique<Executor>(o);
    controller_ = MakeController();
    for (const auto& port : controller_->ports()) port->set_topic(UniqueTopic(port->name()));
  }

  Component& controller() { return *controller_; }
  void Set(const std::string& name, ParamValue v) {
    controller_->mutable_parameters().Set(name, std::move(v));
  }

  FakeArm& AddArm(const FakeArm::Options& o) {
    auto a = std::make_unique<FakeArm>(o);
    for (const auto& port : a->ports()) port->set_topic(UniqueTopic(port->name()));
    arm_ = a.get();
    ex_->Add(std::move(a), "arm", "test.fake_arm");
    return *arm_;
  }

  template <typename T>
  void Send(const std::string& controller_port, double at_s,
            std::function<void(Output<T>&, int64_t)> fn) {
    auto s = std::make_unique<Sender<T>>(at_s, std::move(fn));
    s->FindPort("out")->set_topic(UniqueTopic(controller_port));
    senders_.push_back(std::move(s));
  }

  /// The status and gripper sink, added last; stops the run `linger_s` after
  /// `stop_when` first held.
  StatusSink& AddSink(std::function<bool(const StatusSink::Status&)> stop_when = nullptr,
                      double linger_s = 0) {
    sink_ = std::make_unique<StatusSink>(std::move(stop_when), linger_s);
    sink_->FindPort("status")->set_topic(UniqueTopic("controller_status"));
    sink_->FindPort("gripper")->set_topic(UniqueTopic("close_gripper"));
    sink_ptr_ = sink_.get();
    return *sink_ptr_;
  }

  /// Runs to the end; returns the exit code. Every component must have survived.
  int Run() {
    ex_->Add(std::move(controller_), "controller", kId);
    for (size_t i = 0; i < senders_.size(); ++i)
      ex_->Add(std::move(senders_[i]), "sender" + std::to_string(i), "test.sender");
    if (!sink_ptr_) AddSink();
    ex_->Add(std::move(sink_), "sink", "test.sink");
    int rc;
    if (sim_) {
      LockStepClock clock(ex_.get(), "test");
      rc = ex_->Run();
      clock.Finish();
      sim_steps_ = clock.steps();
    } else {
      rc = ex_->Run();
    }
    for (const auto& st : ex_->stats()) EXPECT_FALSE(st.failed) << st.name << ": " << st.failure;
    return rc;
  }

  int64_t sim_steps() const { return sim_steps_; }

 private:
  bool sim_;
  std::unique_ptr<Executor> ex_;
  std::unique_ptr<Component> controller_;
  std::vector<std::unique_ptr<Component>> senders_;
  FakeArm* arm_ = nullptr;
  std::unique_ptr<StatusSink> sink_;
  StatusSink* sink_ptr_ = nullptr;
  int64_t sim_steps_ = 0;
};

// A trajectory from the arm's start `q0` to `q1`, as the planner times it (trapezoidal,
// half the velocity limits, 2 rad/s^2, a point every 20 ms, with velocities).
std::vector<arm::TrajectoryPoint> Plan(const arm::JointVector& q0, const arm::JointVector& q1,
                                       double period_s = 0.02) {
  return arm::TimeParameterize({q0, q1}, rig::Model().velocity_limits() * 0.5,
                               arm::JointVector::Constant(2.0), period_s);
}

// Publishes `traj` stamped `delay_s` after the send time, so that it starts on a known
// period; `joints` values per point (7, or fewer to make it malformed).
void PublishTrajectory(Output<ssg_msgs_JointTrajectory>& out, int64_t now_ns,
                       const std::vector<arm::TrajectoryPoint>& traj, double delay_s,
                       size_t joints = 7) {
  std::vector<double> values(traj.size() * 14);
  std::vector<ssg_msgs_JointTrajectoryPoint> points(traj.size());
  for (size_t k = 0; k < traj.size(); ++k) {
    double* v = &values[k * 14];
    for (int i = 0; i < 7; ++i) {
      v[i] = traj[k].q[i];
      v[7 + i] = traj[k].qd[i];
    }
    points[k].time_from_start_ns = std::llround(traj[k].time_s * 1e9);
    dds::Borrow(points[k].position_rad, v, joints);
    dds::Borrow(points[k].velocity_radps, v + 7, joints);
  }
  ssg_msgs_JointTrajectory m{};
  static const std::string frame = "base";
  dds::Borrow(m.header.frame_id, frame);
  m.header.stamp_ns = now_ns + std::llround(delay_s * 1e9);
  dds::Borrow(m.points, points);
  out.Publish(m);
}

arm::JointVector Home() { return arm::HomePosition(); }

// --- Plugin metadata ------------------------------------------------------------------

TEST(ControllerPluginTest, IsAControllerWithDocumentedParameters) {
  const auto& d = test_support::LoaderFor(SSG_CONTROLLER_PLUGIN).Find(kId);
  EXPECT_EQ(d.kind, PluginKind::kController);
  auto c = MakeController();
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("rate_hz"), 1000.0);
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("wrench_timeout_s"), 0.05);
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("force_limit_n"), 15.0);
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("slide_force_n"), 1.0);
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("post_contact_slide_s"), 2.0);
  EXPECT_FALSE(c->parameters().GetBool("hold_height_after_contact"));
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("table_height_m"), -0.02);
  EXPECT_THROW(c->mutable_parameters().Set("rate_hz", 0.0), ParameterError);
  EXPECT_THROW(c->mutable_parameters().Set("table_normal", std::vector<double>{0, 1}),
               ParameterError);
  for (const char* port :
       {"joint_states", "wrench", "trajectory", "grasp_goal", "command", "joint_command",
        "external_wrench", "controller_status", "close_gripper"})
    EXPECT_NE(c->FindPort(port), nullptr) << port;
}

TEST(ControllerPluginTest, UnknownSensorLinkFailsConfigureWithAClearMessage) {
  auto c = MakeController();
  c->mutable_parameters().Set("sensor_link", std::string("ati_gamma"));
  try {
    c->Configure();
    FAIL() << "configured with a sensor link the URDF does not have";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("ati_gamma"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor_link"), std::string::npos) << e.what();
  }
}

// --- (1) The watchdog ------------------------------------------------------------------

// Tests that the arm stops when the wrench stream stops (issue 7's test): joint states
// and wrench at 1 kHz, a trajectory moving the arm, then no more wrench after 0.5 s.
// Within the 50 ms timeout (+ 3 periods of transport) the status says ABORTED
// wrench_timeout; from then on every joint command is the same position at zero
// velocity; the gripper is never commanded; the abort latches.
TEST(ControllerPluginTest, WatchdogHoldsTheArmWhenTheWrenchStops) {
  Harness h(/*sim_clock=*/true, /*run_for_s=*/1.0);
  FakeArm::Options o;
  o.q0 = Home();
  o.wrench_until_s = 0.5;
  FakeArm& arm = h.AddArm(o);
  arm::JointVector q1 = Home();
  q1[0] += 0.4;
  q1[3] += 0.3;
  const auto traj = Plan(Home(), q1);
  h.Send<ssg_msgs_JointTrajectory>(
      "trajectory", 0.1, [&](auto& out, int64_t now) { PublishTrajectory(out, now, traj, 0.0); });
  StatusSink& sink = h.AddSink();
  ASSERT_EQ(h.Run(), 0);

  const auto* aborted = sink.First(ssg_msgs_CONTROLLER_ABORTED);
  ASSERT_NE(aborted, nullptr);
  EXPECT_EQ(aborted->reason, "wrench_timeout") << aborted->detail;
  const double last_wrench_s = rig::Seconds(arm.last_wrench_ns - arm.start_ns());
  EXPECT_NEAR(last_wrench_s, 0.499, 1e-9);
  const double latency = aborted->t_s - last_wrench_s;
  std::printf("wrench_timeout reported %.1f ms after the last wrench\n", latency * 1e3);
  EXPECT_GE(latency, 0.050 - 0.0015);  // not before the timeout (1 ms steps)
  EXPECT_LE(latency, 0.050 + 0.003);   // and within it, plus 3 periods
  // The arm was moving when the wrench stopped...
  const auto before = std::find_if(arm.commands.begin(), arm.commands.end(),
                                   [&](const auto& c) { return c.t_s >= aborted->t_s - 0.002; });
  ASSERT_NE(before, arm.commands.end());
  EXPECT_GT((before->q - Home()).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_GT(before->qd.cwiseAbs().maxCoeff(), 0.05);
  // ...and holds one position at zero velocity from the abort on.
  int held = 0;
  const FakeArm::Command* first_held = nullptr;
  for (const auto& c : arm.commands) {
    if (c.t_s < aborted->t_s) continue;
    if (!first_held) first_held = &c;
    EXPECT_EQ(c.q, first_held->q) << "t = " << c.t_s;
    EXPECT_EQ(c.qd, arm::JointVector::Zero()) << "t = " << c.t_s;
    ++held;
  }
  EXPECT_GE(held, 400);
  EXPECT_LT((arm.records().back().q - first_held->q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(sink.gripper.empty());
  EXPECT_EQ(sink.statuses.back().phase, ssg_msgs_CONTROLLER_ABORTED);
  EXPECT_EQ(sink.statuses.back().reason, "wrench_timeout");
}

// Tests the same on the wall clock at 1 kHz, with a margin for a loaded machine: the
// abort comes no earlier than the timeout (less the one period the watchdog is checked
// on) and at most 40 ms after it.
TEST(ControllerPluginTest, WatchdogTripsOnTheWallClockToo) {
  Harness h(/*sim_clock=*/false, /*run_for_s=*/1.0);
  FakeArm::Options o;
  o.q0 = Home();
  o.wrench_until_s = 0.5;
  FakeArm& arm = h.AddArm(o);
  StatusSink& sink = h.AddSink();
  ASSERT_EQ(h.Run(), 0);
  const auto* aborted = sink.First(ssg_msgs_CONTROLLER_ABORTED);
  ASSERT_NE(aborted, nullptr);
  EXPECT_EQ(aborted->reason, "wrench_timeout") << aborted->detail;
  // The watchdog ages once per period: it may trip up to one period (1 ms) early.
  const double latency = (aborted->stamp_ns - arm.last_wrench_ns) * 1e-9;
  EXPECT_GE(latency, 0.050 - 0.0011);
  EXPECT_LE(latency, 0.090);
  const FakeArm::Command* first_held = nullptr;
  for (const auto& c : arm.commands) {
    if (c.t_s * 1e9 + arm.start_ns() < aborted->stamp_ns) continue;
    if (!first_held) first_held = &c;
    EXPECT_EQ(c.q, first_held->q);
    EXPECT_EQ(c.qd, arm::JointVector::Zero());
  }
  ASSERT_NE(first_held, nullptr);
  EXPECT_LT((first_held->q - Home()).cwiseAbs().maxCoeff(), 1e-12);  // it held where it was
}

// --- (2) The descent, the slide, the object ------------------------------------------

// Tests a whole grasp motion on the fake arm: a spring table (5000 N/m, mu 0.4) 2 cm
// under the scoop, an object 3 cm ahead of the scoop tip that slides once pushed with
// 1 N, a sensor bias of ~0.8 N and 0.05 N of noise. The controller takes the bias,
// descends, detects the table, holds ~1 N while sliding along +x with the tilt of eq.
// 3.3.9, detects the object, sends CLOSE once, slides 2 s more and stops.
TEST(ControllerPluginTest, DescendsToTheTableAndSlidesAtOneNewton) {
  const double table_z = -0.02;
  const Eigen::Vector3d p_hand0(0.55, 0.0, table_z + 0.003 + 0.02);  // scoop 2 cm up
  const double alpha = 0.15;
  Harness h(/*sim_clock=*/true, /*run_for_s=*/12.0);
  FakeArm::Options o;
  o.q0 = rig::FlatHandJoints(p_hand0);
  o.table_height_m = table_z;
  o.object_x_m = p_hand0.x() + 0.07 + 0.03;  // scoop 70 mm long, object 3 cm ahead
  o.sensor_bias << 0.4, -0.3, 0.6, 0.01, 0.02, -0.01;
  o.noise_n = 0.05;
  FakeArm& arm = h.AddArm(o);
  h.Send<ssg_msgs_GraspConfiguration>("grasp_goal", 0.2, [&](auto& out, int64_t) {
    ssg_msgs_GraspConfiguration g{};
    static const std::string frame = "base", name = "C1";
    dds::Borrow(g.header.frame_id, frame);
    dds::Borrow(g.name, name);
    g.approach_axis = {1, 0, 0};
    g.alignment_angle_rad = alpha;
    out.Publish(g);
  });
  StatusSink& sink = h.AddSink(
      [](const StatusSink::Status& s) { return s.phase == ssg_msgs_CONTROLLER_DONE; }, 0.6);
  ASSERT_EQ(h.Run(), 0);

  const std::vector<ssg_msgs_ControllerPhase> want = {
      ssg_msgs_CONTROLLER_WAITING, ssg_msgs_CONTROLLER_IDLE,
      ssg_msgs_CONTROLLER_BIAS,    ssg_msgs_CONTROLLER_DESCEND,
      ssg_msgs_CONTROLLER_SLIDE,   ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE,
      ssg_msgs_CONTROLLER_DONE};
  auto phases = sink.Phases();
  if (!phases.empty() && phases.front() != ssg_msgs_CONTROLLER_WAITING)
    phases.insert(phases.begin(), ssg_msgs_CONTROLLER_WAITING);
  ASSERT_EQ(phases, want) << sink.statuses.back().detail;
  const auto* bias = sink.First(ssg_msgs_CONTROLLER_BIAS);
  const auto* descend = sink.First(ssg_msgs_CONTROLLER_DESCEND);
  const auto* slide = sink.First(ssg_msgs_CONTROLLER_SLIDE);
  const auto* post = sink.First(ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE);
  const auto* done = sink.First(ssg_msgs_CONTROLLER_DONE);
  // The bias window (0.5 s at rest) before the descent.
  EXPECT_NEAR(descend->t_s - bias->t_s, 0.5, 0.01);
  // The table is detected within 50 ms of the first touch (20 ms debounce + filter).
  ASSERT_GT(arm.first_table_contact_s(), 0);
  const double detect = slide->t_s - arm.first_table_contact_s();
  EXPECT_GT(detect, 0.015);
  EXPECT_LT(detect, 0.05);

  // The true normal force (the fake table's, not the controller's estimate): the
  // descent arrives softly and the slide holds 1 N.
  double peak_descent = 0;
  std::vector<double> fn;
  for (const auto& r : arm.records()) {
    if (r.t_s < slide->t_s) peak_descent = std::max(peak_descent, r.f_table.z());
    if (r.t_s > slide->t_s + 0.5 && r.t_s < post->t_s) fn.push_back(r.f_table.z());
  }
  EXPECT_LT(peak_descent, 1.4);
  ASSERT_GT(fn.size(), 200u);
  const double mean = std::accumulate(fn.begin(), fn.end(), 0.0) / fn.size();
  const auto [lo, hi] = std::minmax_element(fn.begin(), fn.end());
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_GT(*lo, 0.8);
  EXPECT_LT(*hi, 1.2);

  std::printf(
      "table detected %.1f ms after the touch; peak F_n %.3f N; slide F_n mean %.4f N, std "
      "%.4f N, [%.3f, %.3f] N; object detected %.1f ms after the touch; alpha %.4f rad; %lld "
      "steps\n",
      detect * 1e3, peak_descent, mean,
      std::sqrt(std::accumulate(fn.begin(), fn.end(), 0.0,
                                [&](double a, double x) { return a + (x - mean) * (x - mean); }) /
                fn.size()),
      *lo, *hi, (post->t_s - arm.first_object_contact_s()) * 1e3, done->alpha_rad,
      static_cast<long long>(h.sim_steps()));

  // The slide goes along the approach axis (+x), level with the table.
  const FakeArm::Record* at_slide = nullptr;
  for (const auto& r : arm.records())
    if (!at_slide && r.t_s >= slide->t_s) at_slide = &r;
  const FakeArm::Record& last = arm.records().back();
  const Eigen::Vector3d moved = last.p_hand - at_slide->p_hand;
  EXPECT_GT(moved.x(), 0.06);  // 3 cm to the object + 2 s pushing it
  EXPECT_LT(std::abs(moved.y()), 1e-3);
  for (const auto& r : arm.records()) {
    if (r.t_s < slide->t_s) continue;
    EXPECT_NEAR(r.p_hand.y(), p_hand0.y(), 1e-3) << r.t_s;
  }

  // The object: detected within 100 ms of the touch; CLOSE sent once, then.
  ASSERT_GT(arm.first_object_contact_s(), 0);
  EXPECT_GT(post->t_s, arm.first_object_contact_s());
  EXPECT_LT(post->t_s - arm.first_object_contact_s(), 0.1);
  ASSERT_EQ(sink.gripper.size(), 1u);
  EXPECT_EQ(sink.gripper[0].second, ssg_msgs_GRIPPER_CLOSE);
  EXPECT_NEAR(sink.gripper[0].first, post->t_s, 0.002);
  // 2 s of slide after the contact, then the ramp to rest (2 cm/s at 0.05 m/s^2: 0.4 s).
  EXPECT_GE(done->t_s - post->t_s, 2.0);
  EXPECT_LE(done->t_s - post->t_s, 2.0 + 0.45);
  for (const auto& c : arm.commands) {
    if (c.t_s < done->t_s) continue;
    EXPECT_EQ(c.qd, arm::JointVector::Zero()) << c.t_s;
  }
  // The tilt reached the configuration's alpha (feedback, eq. 3.3.9).
  EXPECT_NEAR(done->alpha_rad, alpha, 0.01);
  // And the arm came to rest: the last commands do not move.
  const auto& c1 = arm.commands.back();
  const auto& c0 = arm.commands[arm.commands.size() - 50];
  EXPECT_LT((c1.q - c0.q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(c1.qd, arm::JointVector::Zero());
  // No abort on the way.
  EXPECT_EQ(sink.First(ssg_msgs_CONTROLLER_ABORTED), nullptr);
}

// Tests the law's own failure path: with no table within reach the descent gives up
// after max_descent_time_s with FAILED table_not_found, ramps to rest and holds; the
// gripper is not commanded.
TEST(ControllerPluginTest, ReportsTableNotFoundAndStops) {
  const Eigen::Vector3d p_hand0(0.55, 0.0, 0.003);
  Harness h(/*sim_clock=*/true, /*run_for_s=*/4.0);
  h.Set("max_descent_time_s", 1.0);
  h.Set("table_height_m", -0.5);  // far below: never reached in 1 s
  FakeArm::Options o;
  o.q0 = rig::FlatHandJoints(p_hand0);
  o.table_height_m = -0.5;
  FakeArm& arm = h.AddArm(o);
  h.Send<ssg_msgs_GraspConfiguration>("grasp_goal", 0.1, [&](auto& out, int64_t) {
    ssg_msgs_GraspConfiguration g{};
    g.approach_axis = {1, 0, 0};
    out.Publish(g);
  });
  StatusSink& sink = h.AddSink(
      [](const StatusSink::Status& s) { return s.phase == ssg_msgs_CONTROLLER_FAILED; }, 1.0);
  ASSERT_EQ(h.Run(), 0);
  const auto* descend = sink.First(ssg_msgs_CONTROLLER_DESCEND);
  const auto* failed = sink.First(ssg_msgs_CONTROLLER_FAILED);
  ASSERT_NE(descend, nullptr);
  ASSERT_NE(failed, nullptr);
  EXPECT_EQ(failed->reason, "table_not_found");
  EXPECT_NEAR(failed->t_s - descend->t_s, 1.0, 0.003);
  // It went down at the saturated force's speed (k_f * 4.92 N = 2.46 cm/s, after the
  // 0.5 m/s^2 ramp) and stopped.
  const double dz = arm.records().back().p_hand.z() - p_hand0.z();
  EXPECT_NEAR(dz, -0.0246, 0.002);
  const auto& c1 = arm.commands.back();
  EXPECT_EQ(c1.qd, arm::JointVector::Zero());
  EXPECT_LT((c1.q - arm.commands[arm.commands.size() - 100].q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(sink.gripper.empty());
}

// --- (3) Trajectories ------------------------------------------------------------------

// Tests that a planner's trajectory (points every 20 ms) is followed: the 1 kHz commands
// lie on the same profile sampled every 1 ms (to 2e-4 rad: the Hermite interpolation's
// error on a trapezoidal profile), the arm ends exactly on the last point, and the
// status goes TRAJECTORY -> HOLD when the trajectory's time is over.
TEST(ControllerPluginTest, FollowsAJointTrajectory) {
  Harness h(/*sim_clock=*/true, /*run_for_s=*/3.0);
  FakeArm::Options o;
  o.q0 = Home();
  FakeArm& arm = h.AddArm(o);
  arm::JointVector q1 = Home();
  q1 << 0.3, -0.34, 0.1, -1.97, 0.0, 1.0, 0.76;  // towards the thesis's final pose
  const auto traj = Plan(Home(), q1, 0.02);
  const auto fine = Plan(Home(), q1, 0.001);
  const double start_s = 0.1 + 0.01;  // sent at 0.1 s, stamped 10 ms later
  h.Send<ssg_msgs_JointTrajectory>(
      "trajectory", 0.1, [&](auto& out, int64_t now) { PublishTrajectory(out, now, traj, 0.01); });
  StatusSink& sink = h.AddSink(
      [](const StatusSink::Status& s) { return s.phase == ssg_msgs_CONTROLLER_HOLD; }, 0.2);
  ASSERT_EQ(h.Run(), 0);

  const double duration = traj.back().time_s;
  ASSERT_GT(duration, 0.5);
  const auto* running = sink.First(ssg_msgs_CONTROLLER_TRAJECTORY);
  const auto* hold = sink.First(ssg_msgs_CONTROLLER_HOLD);
  ASSERT_NE(running, nullptr);
  ASSERT_NE(hold, nullptr);
  EXPECT_NEAR(hold->t_s, start_s + duration, 0.0015);
  EXPECT_EQ(hold->command_stamp_ns, running->command_stamp_ns);
  double worst = 0;
  size_t compared = 0;
  for (const auto& c : arm.commands) {
    const double t = c.t_s - start_s;
    if (t < 0 || t > duration) continue;
    const auto it = std::lower_bound(fine.begin(), fine.end(), t - 1e-9,
                                     [](const auto& p, double x) { return p.time_s < x; });
    if (it == fine.end() || std::abs(it->time_s - t) > 1e-6) continue;
    worst = std::max(worst, (c.q - it->q).cwiseAbs().maxCoeff());
    ++compared;
  }
  EXPECT_GT(compared, static_cast<size_t>(duration * 900));
  EXPECT_LT(worst, 2e-4);
  EXPECT_LT((arm.records().back().q - q1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(sink.statuses.back().tracking_error_rad, 1e-12);
}

// Tests that joint states are read by their names, whatever order a driver sends them
// in: the fake arm names its joints shuffled; the controller holds the arm where it is
// (not at a permutation of it), takes a trajectory that starts there (the start check
// would refuse it otherwise), follows it to its end, and commands in the URDF's order.
TEST(ControllerPluginTest, ReadsJointStatesByNameInAnyOrder) {
  Harness h(/*sim_clock=*/true, /*run_for_s=*/3.0);
  FakeArm::Options o;
  o.q0 = rig::FlatHandJoints(Eigen::Vector3d(0.55, 0.0, 0.003));  // seven different angles
  o.publish_order = {3, 6, 0, 5, 1, 4, 2};
  FakeArm& arm = h.AddArm(o);
  arm::JointVector q1 = o.q0;
  q1[0] += 0.2;
  q1[5] -= 0.1;
  const auto traj = Plan(o.q0, q1);
  h.Send<ssg_msgs_JointTrajectory>(
      "trajectory", 0.1, [&](auto& out, int64_t now) { PublishTrajectory(out, now, traj, 0.0); });
  StatusSink& sink = h.AddSink(
      [](const StatusSink::Status& s) { return s.phase == ssg_msgs_CONTROLLER_HOLD; }, 0.1);
  ASSERT_EQ(h.Run(), 0);

  EXPECT_EQ(sink.FirstRejection(), nullptr) << sink.FirstRejection()->rejection;
  EXPECT_EQ(sink.First(ssg_msgs_CONTROLLER_ABORTED), nullptr);
  ASSERT_NE(sink.First(ssg_msgs_CONTROLLER_HOLD), nullptr) << sink.statuses.back().detail;
  ASSERT_FALSE(arm.commands.empty());
  EXPECT_EQ(arm.commands.front().q, o.q0);  // IDLE holds the measured position, by name
  EXPECT_LT((arm.records().back().q - q1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(sink.statuses.back().tracking_error_rad, 1e-12);
}

// --- (4) Bad inputs ----------------------------------------------------------------------

struct BadInput {
  FakeArm::Options::Inject inject;
  const char* reason;
  const char* detail;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.reason << " (" << b.detail << ")"; }

class ControllerBadInputTest : public ::testing::TestWithParam<BadInput> {};

// Tests that one malformed sample (NaN, a wrong joint count) aborts with a clear reason,
// holds the arm, and does not take the process down.
TEST_P(ControllerBadInputTest, AbortsWithAClearReason) {
  Harness h(/*sim_clock=*/true, /*run_for_s=*/0.6);
  FakeArm::Options o;
  o.q0 = Home();
  o.inject = GetParam().inject;
  o.inject_at_s = 0.3;
  FakeArm& arm = h.AddArm(o);
  StatusSink& sink = h.AddSink();
  ASSERT_EQ(h.Run(), 0);
  const auto* aborted = sink.First(ssg_msgs_CONTROLLER_ABORTED);
  ASSERT_NE(aborted, nullptr);
  EXPECT_EQ(aborted->reason, GetParam().reason);
  EXPECT_NE(aborted->detail.find(GetParam().detail), std::string::npos) << aborted->detail;
  EXPECT_NEAR(aborted->t_s, 0.3, 0.003);
  for (const auto& c : arm.commands) {
    EXPECT_TRUE(c.q.allFinite());
    if (c.t_s >= aborted->t_s) {
      EXPECT_EQ(c.q, Home());
      EXPECT_EQ(c.qd, arm::JointVector::Zero());
    }
  }
  EXPECT_EQ(sink.statuses.back().phase, ssg_msgs_CONTROLLER_ABORTED);
}

INSTANTIATE_TEST_SUITE_P(
    Samples, ControllerBadInputTest,
    ::testing::Values(BadInput{FakeArm::Options::Inject::kNanJoint, "bad_joint_state",
                               "joint_states: position_rad[3] (iiwa_joint_4) is NaN"},
                      BadInput{FakeArm::Options::Inject::kNanWrench, "bad_wrench",
                               "wrench is not finite"},
                      BadInput{FakeArm::Options::Inject::kSixJoints, "bad_joint_state",
                               "joint_states: name has 6 entries, expected 7 or none"}),
    [](const ::testing::TestParamInfo<BadInput>& i) {
      switch (i.param.inject) {
        case FakeArm::Options::Inject::kNanJoint:
          return std::string("NanJointState");
        case FakeArm::Options::Inject::kNanWrench:
          return std::string("NanWrench");
        default:
          return std::string("SixJoints");
      }
    });

// Tests that a trajectory with 6 values per point is refused with a message naming the
// point and the joint count, and the arm keeps holding; and that a RESET after an ABORT
// command brings the controller back to IDLE at the measured position.
TEST(ControllerPluginTest, RefusesAMalformedTrajectoryAndResetsAfterAnAbort) {
  Harness h(/*sim_clock=*/true, /*run_for_s=*/0.8);
  FakeArm::Options o;
  o.q0 = Home();
  FakeArm& arm = h.AddArm(o);
  arm::JointVector q1 = Home();
  q1[0] += 0.2;
  const auto traj = Plan(Home(), q1);
  h.Send<ssg_msgs_JointTrajectory>("trajectory", 0.1, [&](auto& out, int64_t now) {
    PublishTrajectory(out, now, traj, 0.0, /*joints=*/6);
  });
  auto command = [](ssg_msgs_ControllerCommandType type) {
    return [type](Output<ssg_msgs_ControllerCommand>& out, int64_t) {
      ssg_msgs_ControllerCommand c{};
      static const std::string reason = "test";
      dds::Borrow(c.reason, reason);
      c.command = type;
      out.Publish(c);
    };
  };
  h.Send<ssg_msgs_ControllerCommand>("command", 0.3, command(ssg_msgs_CONTROLLER_CMD_ABORT));
  h.Send<ssg_msgs_ControllerCommand>("command", 0.5, command(ssg_msgs_CONTROLLER_CMD_RESET));
  StatusSink& sink = h.AddSink();
  ASSERT_EQ(h.Run(), 0);

  const StatusSink::Status* refused = sink.FirstRejection();
  ASSERT_NE(refused, nullptr);
  EXPECT_EQ(refused->rejection,
            "bad_trajectory: points[0].position_rad has 6 value(s), expected 7 (iiwa_joint_1, "
            "iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5, iiwa_joint_6, iiwa_joint_7)");
  EXPECT_EQ(refused->phase, ssg_msgs_CONTROLLER_IDLE);
  EXPECT_EQ(sink.First(ssg_msgs_CONTROLLER_TRAJECTORY), nullptr);
  const auto* aborted = sink.First(ssg_msgs_CONTROLLER_ABORTED);
  ASSERT_NE(aborted, nullptr);
  EXPECT_EQ(aborted->reason, "abort_requested");
  EXPECT_EQ(sink.statuses.back().phase, ssg_msgs_CONTROLLER_IDLE);
  EXPECT_EQ(sink.statuses.back().reason, "");
  for (const auto& c : arm.commands) EXPECT_EQ(c.q, Home());
}

// Tests that a goal whose approach axis is far from the hand's is refused (the arm is
// not at a pre-grasp pose for it), with the angle in the message, and nothing moves.
TEST(ControllerPluginTest, RefusesAGoalTheHandIsNotAlignedWith) {
  const Eigen::Vector3d p_hand0(0.55, 0.0, 0.003);
  Harness h(/*sim_clock=*/true, /*run_for_s=*/0.5);
  FakeArm::Options o;
  o.q0 = rig::FlatHandJoints(p_hand0);  // {H} y along +x
  FakeArm& arm = h.AddArm(o);
  h.Send<ssg_msgs_GraspConfiguration>("grasp_goal", 0.1, [&](auto& out, int64_t) {
    ssg_msgs_GraspConfiguration g{};
    g.approach_axis = {0, 1, 0};  // 90 degrees off
    out.Publish(g);
  });
  StatusSink& sink = h.AddSink();
  ASSERT_EQ(h.Run(), 0);
  const StatusSink::Status* refused = sink.FirstRejection();
  ASSERT_NE(refused, nullptr);
  EXPECT_NE(refused->rejection.find("bad_goal: the hand's approach axis ({H} y) is 90.0 deg"),
            std::string::npos)
      << refused->rejection;
  EXPECT_EQ(sink.First(ssg_msgs_CONTROLLER_BIAS), nullptr);
  for (const auto& c : arm.commands) EXPECT_EQ(c.q, o.q0);
}

// The x the hand has slid from the descent start when the object counts as met by
// distance (no object in the fake world: only vision_contact_overrun_m can say it),
// with the grasp goal's object_distance_m when `goal_distance_m` is set.
double SlideToContactByDistance(std::optional<double> goal_distance_m) {
  const double table_z = -0.02;
  const Eigen::Vector3d p_hand0(0.55, 0.0, table_z + 0.003 + 0.01);
  Harness h(/*sim_clock=*/true, /*run_for_s=*/14.0);
  h.Set("object_distance_m", 0.03);
  h.Set("vision_contact_overrun_m", 0.02);
  FakeArm::Options o;
  o.q0 = rig::FlatHandJoints(p_hand0);
  o.table_height_m = table_z;
  FakeArm& arm = h.AddArm(o);
  h.Send<ssg_msgs_GraspConfiguration>("grasp_goal", 0.2, [&](auto& out, int64_t) {
    ssg_msgs_GraspConfiguration g{};
    g.approach_axis = {1, 0, 0};
    if (goal_distance_m) {
      g.has_object_distance = true;
      g.object_distance_m = *goal_distance_m;
    }
    out.Publish(g);
  });
  StatusSink& sink = h.AddSink([](const StatusSink::Status& s) {
    return s.phase == ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE;
  });
  EXPECT_EQ(h.Run(), 0);
  const auto* post = sink.First(ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE);
  if (post == nullptr) {
    ADD_FAILURE() << "no object contact: " << sink.statuses.back().detail;
    return 0;
  }
  const FakeArm::Record* at = nullptr;
  for (const auto& r : arm.records())
    if (!at && r.t_s >= post->t_s) at = &r;
  if (at == nullptr) at = &arm.records().back();
  return at->p_hand.x() - p_hand0.x();
}

// Tests that the contact by distance fires vision_contact_overrun_m past the grasp
// goal's object_distance_m when the goal sets it (the task's, for a farther pre-grasp),
// and past the parameter's when it does not.
TEST(ControllerPluginTest, ContactByDistanceUsesTheGoalsObjectDistance) {
  EXPECT_NEAR(SlideToContactByDistance(std::nullopt), 0.03 + 0.02, 0.003);
  EXPECT_NEAR(SlideToContactByDistance(0.09), 0.09 + 0.02, 0.003);
  EXPECT_NEAR(SlideToContactByDistance(0.0), 0.0 + 0.02, 0.003);
}

// Tests that a goal setting a non-finite or negative object_distance_m is refused with
// the value in the message, and nothing moves.
TEST(ControllerPluginTest, RefusesAGoalWithABadObjectDistance) {
  for (const double d :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -0.01}) {
    const Eigen::Vector3d p_hand0(0.55, 0.0, 0.003);
    Harness h(/*sim_clock=*/true, /*run_for_s=*/0.5);
    FakeArm::Options o;
    o.q0 = rig::FlatHandJoints(p_hand0);
    FakeArm& arm = h.AddArm(o);
    h.Send<ssg_msgs_GraspConfiguration>("grasp_goal", 0.1, [&](auto& out, int64_t) {
      ssg_msgs_GraspConfiguration g{};
      g.approach_axis = {1, 0, 0};
      g.has_object_distance = true;
      g.object_distance_m = d;
      out.Publish(g);
    });
    StatusSink& sink = h.AddSink();
    ASSERT_EQ(h.Run(), 0);
    const StatusSink::Status* refused = sink.FirstRejection();
    ASSERT_NE(refused, nullptr) << d;
    EXPECT_NE(refused->rejection.find("bad_goal: object_distance_m " + fmt::format("{}", d) +
                                      " (the scoop edge to the object's near face) must be "
                                      "finite and >= 0"),
              std::string::npos)
        << refused->rejection;
    EXPECT_EQ(sink.First(ssg_msgs_CONTROLLER_BIAS), nullptr);
    for (const auto& c : arm.commands) EXPECT_EQ(c.q, o.q0);
  }
}

}  // namespace
}  // namespace ssg::controller
