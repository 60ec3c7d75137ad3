// The controller's phase machine without DDS: ArmController stepped at 1 kHz against
// the plain fake arm (fake_arm_plant.h), every output looked at as a value.

#include "ssg/control/arm_controller.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "fake_arm_plant.h"
#include "ssg/arm/scene.h"
#include "ssg/arm/time_parameterization.h"
#include "ssg/control/sensor_tool.h"

namespace ssg::control {
namespace {

using fake_arm::FakeArmPlant;
using fake_arm::FlatHandJoints;
using fake_arm::Model;
using Kind = ArmController::Output::Kind;
using Phase = ArmController::Phase;
using Status = ArmController::Status;

constexpr int64_t kPeriodNs = 1'000'000;

int64_t Ns(double s) { return std::llround(s * 1e9); }

const SensorTool& Tool() {
  static const SensorTool t =
      ReadSensorToolFile(SSG_CONTROL_TEST_URDF, "iiwa_link_ee", "ft_sensor");
  return t;
}

ArmController MakeController(const ArmController::Params& p = {}) {
  ArmController c(p, Model(), Tool().X_flange_sensor, Tool().tool);
  c.Activate();
  return c;
}

/// The planner's kind of trajectory from `q0` to `q1` (trapezoidal, half the velocity
/// limits, 2 rad/s^2, a point every 20 ms, with velocities).
std::vector<TrajectoryFollower::Point> Plan(const arm::JointVector& q0,
                                            const arm::JointVector& q1) {
  std::vector<TrajectoryFollower::Point> out;
  for (const arm::TrajectoryPoint& p : arm::TimeParameterize(
           {q0, q1}, Model().velocity_limits() * 0.5, arm::JointVector::Constant(2.0), 0.02))
    out.push_back({p.time_s, p.q, p.qd});
  return out;
}

ArmController::GraspGoal Goal(double alpha_rad = 0.0) {
  ArmController::GraspGoal g;
  g.stamp_ns = 42;
  g.frame_id = "base";
  g.name = "C1";
  g.approach_axis = Eigen::Vector3d::UnitX();
  g.alignment_angle_rad = alpha_rad;
  return g;
}

/// The controller in a loop with the fake arm. Each 1 ms period: the arm moves to the
/// last joint command and reads its sensors, the controller takes the joint state and
/// the wrench (unless a test stops them or alters them), then runs its period. Every
/// output is kept with its time.
class Loop {
 public:
  struct Logged {
    double t_s;
    ArmController::Output out;
  };

  explicit Loop(const FakeArmPlant::Options& o, const ArmController::Params& p = {})
      : controller(MakeController(p)), plant(o, Tool().tool) {}

  void Step() {
    now_ns += kPeriodNs;
    FakeArmPlant::Reading r = plant.Step(t_s(), kPeriodNs * 1e-9);
    if (alter) alter(&r);
    if (feed_joints) controller.OnJointState(now_ns, now_ns, r.q, r.qd);
    if (feed_wrench) controller.OnWrench(now_ns, r.wrench_S);
    controller.Tick(now_ns);
    Collect();
  }
  void RunFor(double s) {
    const int64_t end = now_ns + Ns(s);
    while (now_ns < end) Step();
  }
  /// Steps until `done` holds; false if it did not within `max_s`.
  bool RunUntil(const std::function<bool()>& done, double max_s) {
    const int64_t end = now_ns + Ns(max_s);
    while (!done()) {
      if (now_ns >= end) return false;
      Step();
    }
    return true;
  }
  bool RunUntilPhase(Phase p, double max_s) {
    return RunUntil([&] { return controller.phase() == p; }, max_s);
  }
  /// Takes the outputs of a call made by the test.
  void Collect() {
    for (ArmController::Output& o : controller.TakeOutputs()) {
      if (o.kind == Kind::kJointCommand) plant.SetTarget(o.q_rad);
      log.push_back({t_s(), std::move(o)});
    }
  }

  double t_s() const { return now_ns * 1e-9; }
  std::vector<const Logged*> All(Kind kind) const {
    std::vector<const Logged*> out;
    for (const auto& l : log)
      if (l.out.kind == kind) out.push_back(&l);
    return out;
  }
  /// The first status in `phase` (nullptr if none).
  const Logged* First(Phase phase) const {
    for (const auto& l : log)
      if (l.out.kind == Kind::kStatus && l.out.status.phase == phase) return &l;
    return nullptr;
  }
  /// The distinct phases in the order they were reported.
  std::vector<Phase> Phases() const {
    std::vector<Phase> out;
    for (const Logged* l : All(Kind::kStatus))
      if (out.empty() || out.back() != l->out.status.phase) out.push_back(l->out.status.phase);
    return out;
  }
  const Status& LastStatus() const { return All(Kind::kStatus).back()->out.status; }
  const ArmController::Output& LastCommand() const { return All(Kind::kJointCommand).back()->out; }

  ArmController controller;
  FakeArmPlant plant;
  int64_t now_ns = 0;
  bool feed_joints = true, feed_wrench = true;
  std::function<void(FakeArmPlant::Reading*)> alter;
  std::vector<Logged> log;
};

/// The number `format` (one %lf, the rest literal) reads in `text`; NaN (and a
/// failure) if the text does not have that form.
double ValueIn(const std::string& text, const std::string& format) {
  double v = std::nan("");
  int end = -1;
  const int n = std::sscanf(text.c_str(), (format + "%n").c_str(), &v, &end);
  if (n != 1 || end != static_cast<int>(text.size())) {
    ADD_FAILURE() << "'" << text << "' is not of the form '" << format << "'";
    return std::nan("");
  }
  return v;
}

FakeArmPlant::Options AtHome() {
  FakeArmPlant::Options o;
  o.q0 = arm::HomePosition();
  return o;
}

// --- Start-up ----------------------------------------------------------------------

// Tests that nothing is commanded until both streams arrive, that the status says which
// one is missing, and that the controller then holds the measured position (IDLE).
TEST(ArmControllerTest, WaitsForBothStreamsThenHoldsTheMeasuredPosition) {
  ArmController c = MakeController();
  const arm::JointVector q0 = arm::HomePosition();
  c.Tick(Ns(0.001));
  std::vector<ArmController::Output> out = c.TakeOutputs();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::kStatus);
  EXPECT_EQ(out[0].status.phase, Phase::kWaiting);
  EXPECT_EQ(out[0].status.detail, "waiting for joint_states and wrench");

  c.OnJointState(Ns(0.002), Ns(0.002), q0, arm::JointVector::Zero());
  c.Tick(Ns(0.030));  // a status period later
  out = c.TakeOutputs();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].status.detail, "waiting for wrench");

  c.OnWrench(Ns(0.031), Wrench6::Zero());
  c.Tick(Ns(0.031));
  out = c.TakeOutputs();
  ASSERT_EQ(out.size(), 2u);  // the phase change, logged and reported; no command yet
  EXPECT_EQ(out[0].kind, Kind::kInfo);
  EXPECT_EQ(out[0].text,
            "WAITING -> IDLE: joint states and wrench arriving: holding the measured position");
  EXPECT_EQ(out[1].status.phase, Phase::kIdle);

  c.OnJointState(Ns(0.032), Ns(0.032), q0, arm::JointVector::Zero());
  c.OnWrench(Ns(0.032), Wrench6::Zero());
  c.Tick(Ns(0.032));
  out = c.TakeOutputs();
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out[0].kind, Kind::kJointCommand);
  EXPECT_EQ(out[0].q_rad, q0);
  EXPECT_EQ(out[0].qd_radps, arm::JointVector::Zero());
  EXPECT_EQ(out[1].kind, Kind::kExternalWrench);
}

// Tests that statuses come at status_period_s while nothing changes.
TEST(ArmControllerTest, PublishesTheStatusAtItsRate) {
  Loop loop(AtHome());
  loop.RunFor(0.2);
  const auto statuses = loop.All(Kind::kStatus);
  ASSERT_GE(statuses.size(), 10u);
  for (size_t i = 2; i < statuses.size(); ++i)
    EXPECT_NEAR(statuses[i]->t_s - statuses[i - 1]->t_s, 0.02, 1e-9);
  EXPECT_EQ(loop.Phases(), std::vector<Phase>{Phase::kIdle});
}

// --- Trajectories --------------------------------------------------------------------

// Tests that a trajectory is followed to its last point, then held: TRAJECTORY -> HOLD,
// with the trajectory's stamp on both statuses.
TEST(ArmControllerTest, TrajectoryEndsInHoldAtItsLastPoint) {
  Loop loop(AtHome());
  loop.RunFor(0.01);
  arm::JointVector q1 = arm::HomePosition();
  q1[0] += 0.3;
  q1[3] += 0.2;
  const auto traj = Plan(arm::HomePosition(), q1);
  const int64_t stamp = loop.now_ns;
  loop.controller.OnTrajectory(loop.now_ns, stamp, traj, true);
  loop.Collect();
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kHold, 5.0));
  loop.RunFor(0.1);

  EXPECT_EQ(loop.Phases(), (std::vector<Phase>{Phase::kIdle, Phase::kTrajectory, Phase::kHold}));
  const auto* running = loop.First(Phase::kTrajectory);
  const auto* hold = loop.First(Phase::kHold);
  EXPECT_EQ(running->out.status.command_stamp_ns, stamp);
  EXPECT_EQ(hold->out.status.command_stamp_ns, stamp);
  EXPECT_EQ(running->out.status.detail,
            fmt::format("{} points over {:.3f} s", traj.size(), traj.back().time_s));
  EXPECT_EQ(hold->out.status.detail.rfind("trajectory done after", 0), 0u)
      << hold->out.status.detail;
  EXPECT_NEAR(hold->t_s - running->t_s, traj.back().time_s, 0.0015);
  EXPECT_LT((loop.LastCommand().q_rad - q1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(loop.LastCommand().qd_radps, arm::JointVector::Zero());
  EXPECT_LT(loop.LastStatus().tracking_error_rad, 1e-12);
}

// Tests that HOLD stops a trajectory where it is commanded, and that the position is
// held from then on.
TEST(ArmControllerTest, HoldStopsATrajectoryWhereItIs) {
  Loop loop(AtHome());
  loop.RunFor(0.01);
  arm::JointVector q1 = arm::HomePosition();
  q1[0] += 0.5;
  loop.controller.OnTrajectory(loop.now_ns, loop.now_ns, Plan(arm::HomePosition(), q1), true);
  loop.RunFor(0.5);
  loop.controller.OnCommand(loop.now_ns, 7, ArmController::Command::kHold, "test");
  loop.Collect();
  EXPECT_EQ(loop.controller.phase(), Phase::kHold);
  EXPECT_EQ(loop.LastStatus().detail, "HOLD command: test");
  const arm::JointVector held = loop.LastCommand().q_rad;
  EXPECT_GT(std::abs(held[0] - arm::HomePosition()[0]), 0.05);
  loop.RunFor(0.1);
  EXPECT_EQ(loop.LastCommand().q_rad, held);
  EXPECT_EQ(loop.LastCommand().qd_radps, arm::JointVector::Zero());
}

// Tests that a trajectory the follower refuses replaces the one in execution by a hold.
TEST(ArmControllerTest, ARefusedTrajectoryStopsTheOneInExecution) {
  Loop loop(AtHome());
  loop.RunFor(0.01);
  arm::JointVector q1 = arm::HomePosition();
  q1[0] += 0.5;
  loop.controller.OnTrajectory(loop.now_ns, loop.now_ns, Plan(arm::HomePosition(), q1), true);
  loop.RunFor(0.3);
  arm::JointVector far = arm::HomePosition();
  far[1] += 0.3;
  loop.controller.OnTrajectory(loop.now_ns, 9, {{0.0, far, arm::JointVector::Zero()}}, false);
  loop.Collect();
  EXPECT_EQ(loop.controller.phase(), Phase::kHold);
  const Status s = loop.controller.status();
  EXPECT_EQ(s.detail, "the trajectory in execution was replaced by a refused one: holding");
  EXPECT_EQ(s.rejected_stamp_ns, 9);
  EXPECT_EQ(s.rejection.rfind("bad_trajectory: the first point (t = 0) is 0.", 0), 0u)
      << s.rejection;
}

// --- The grasp -----------------------------------------------------------------------

// Tests a whole grasp on the fake arm (a spring table 2 cm under the scoop, an object
// 3 cm ahead of the scoop tip that slides once pushed with 1 N, a sensor bias and 0.05 N
// of noise): BIAS -> DESCEND -> SLIDE -> POST_CONTACT_SLIDE -> DONE, one close request
// at the object contact, the slide at ~1 N, the tilt of eq. 3.3.9 reached, at rest.
TEST(ArmControllerTest, GraspGoesFromBiasToDoneWithOneCloseRequest) {
  const double table_z = -0.02, alpha = 0.15;
  const Eigen::Vector3d p_hand0(0.55, 0.0, table_z + 0.003 + 0.02);
  FakeArmPlant::Options o;
  o.q0 = FlatHandJoints(p_hand0);
  o.table_height_m = table_z;
  o.object_x_m = p_hand0.x() + 0.07 + 0.03;  // scoop 70 mm long, object 3 cm ahead
  o.sensor_bias << 0.4, -0.3, 0.6, 0.01, 0.02, -0.01;
  o.noise_n = 0.05;
  Loop loop(o);
  loop.RunFor(0.1);
  loop.controller.OnGoal(loop.now_ns, Goal(alpha));
  loop.Collect();
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kDone, 12.0)) << loop.LastStatus().detail;
  loop.RunFor(0.2);

  EXPECT_EQ(loop.Phases(),
            (std::vector<Phase>{Phase::kIdle, Phase::kBias, Phase::kDescend, Phase::kSlide,
                                Phase::kPostContactSlide, Phase::kDone}));
  const auto* bias = loop.First(Phase::kBias);
  const auto* descend = loop.First(Phase::kDescend);
  const auto* slide = loop.First(Phase::kSlide);
  const auto* post = loop.First(Phase::kPostContactSlide);
  const auto* done = loop.First(Phase::kDone);
  EXPECT_EQ(bias->out.status.detail,
            "grasp goal C1 (object 0): approach [1.000, 0.000, 0.000], alpha 0.150 rad, object "
            "0.0300 m ahead (object_distance_m); taking the F/T bias at rest");
  EXPECT_EQ(bias->out.status.command_stamp_ns, 42);
  EXPECT_NEAR(descend->t_s - bias->t_s, 0.5, 0.01);  // the bias window at rest
  EXPECT_EQ(slide->out.status.detail.rfind("table contact at ", 0), 0u);
  EXPECT_TRUE(slide->out.status.table_contact);
  EXPECT_LT(slide->t_s - loop.plant.first_table_contact_s, 0.05);

  // One close request, with the object contact, and close_sent on the status from then.
  const auto closes = loop.All(Kind::kCloseGripper);
  ASSERT_EQ(closes.size(), 1u);
  EXPECT_DOUBLE_EQ(closes[0]->t_s, post->t_s);
  EXPECT_FALSE(slide->out.status.close_sent);
  EXPECT_TRUE(post->out.status.close_sent);
  EXPECT_TRUE(loop.LastStatus().close_sent);
  EXPECT_GT(post->t_s, loop.plant.first_object_contact_s);
  EXPECT_LT(post->t_s - loop.plant.first_object_contact_s, 0.1);

  // The true table force of the slide: ~1 N.
  std::vector<double> fn;
  for (const auto& r : loop.plant.records)
    if (r.t_s > slide->t_s + 0.5 && r.t_s < post->t_s) fn.push_back(r.f_table.z());
  ASSERT_GT(fn.size(), 200u);
  EXPECT_NEAR(std::accumulate(fn.begin(), fn.end(), 0.0) / fn.size(), 1.0, 0.05);

  // 2 s of slide after the contact, then the ramp to rest; the tilt reached.
  EXPECT_GE(done->t_s - post->t_s, 2.0);
  EXPECT_LE(done->t_s - post->t_s, 2.45);
  EXPECT_NEAR(done->out.status.alpha_rad, alpha, 0.01);
  for (const auto* c : loop.All(Kind::kJointCommand)) {
    if (c->t_s <= done->t_s) continue;
    EXPECT_EQ(c->out.qd_radps, arm::JointVector::Zero()) << c->t_s;
  }
}

// Tests the law's failure on the arm: no table within max_descent_time_s -> FAILED
// table_not_found with the height, the arm ramps to rest, no close request.
TEST(ArmControllerTest, ReportsTableNotFound) {
  ArmController::Params p;
  p.law.max_descent_time_s = 1.0;
  p.table_height_m = -0.5;
  FakeArmPlant::Options o;
  o.q0 = FlatHandJoints(Eigen::Vector3d(0.55, 0.0, 0.003));
  o.table_height_m = -0.5;
  Loop loop(o, p);
  loop.RunFor(0.1);
  loop.controller.OnGoal(loop.now_ns, Goal());
  loop.Collect();
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kFailed, 4.0));
  loop.RunFor(0.5);
  const auto* descend = loop.First(Phase::kDescend);
  const auto* failed = loop.First(Phase::kFailed);
  EXPECT_EQ(failed->out.status.reason, "table_not_found");
  EXPECT_EQ(failed->out.status.detail.rfind(
                "table_not_found: no table contact within 1 s (height 0.4", 0),
            0u)
      << failed->out.status.detail;
  EXPECT_NEAR(failed->t_s - descend->t_s, 1.0, 0.003);
  EXPECT_TRUE(loop.All(Kind::kCloseGripper).empty());
  EXPECT_EQ(loop.LastCommand().qd_radps, arm::JointVector::Zero());
  EXPECT_EQ(loop.LastStatus().phase, Phase::kFailed);
}

// Tests that a bias that cannot settle (a wrench spreading more than 1 N) fails the grasp
// after bias_timeout_s, and that a new command is accepted after it.
TEST(ArmControllerTest, BiasThatDoesNotSettleFails) {
  ArmController::Params p;
  p.bias_timeout_s = 1.0;
  FakeArmPlant::Options o;
  o.q0 = FlatHandJoints(Eigen::Vector3d(0.55, 0.0, 0.003));
  o.noise_n = 1.0;
  Loop loop(o, p);
  loop.RunFor(0.1);
  loop.controller.OnGoal(loop.now_ns, Goal());
  loop.Collect();
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kFailed, 2.0)) << loop.LastStatus().detail;
  EXPECT_NEAR(loop.First(Phase::kFailed)->t_s - loop.First(Phase::kBias)->t_s, 1.0, 0.002);
  EXPECT_EQ(loop.LastStatus().reason, "bias_not_settled");
  EXPECT_EQ(loop.LastStatus().detail,
            "bias_not_settled: no 0.50 s at rest with a steady wrench within bias_timeout_s = 1 "
            "s");
  loop.controller.OnTrajectory(loop.now_ns, loop.now_ns, {{0.5, o.q0, arm::JointVector::Zero()}},
                               false);
  loop.Collect();
  EXPECT_EQ(loop.controller.phase(), Phase::kTrajectory);
}

// --- Safety ----------------------------------------------------------------------------

/// A loop at home that has reached IDLE and moves on a trajectory (so that a trip has
/// something to stop).
Loop MovingAtHome(const ArmController::Params& p = {}) {
  Loop loop(AtHome(), p);
  loop.RunFor(0.01);
  arm::JointVector q1 = arm::HomePosition();
  q1[0] += 0.4;
  loop.controller.OnTrajectory(loop.now_ns, loop.now_ns, Plan(arm::HomePosition(), q1), true);
  loop.RunFor(0.3);
  return loop;
}

// Tests that after a trip every command is the position commanded at the trip, at zero
// velocity, and that the gripper is never asked for anything.
void ExpectHeldFrom(const Loop& loop, double t_abort_s) {
  const ArmController::Output* first = nullptr;
  int held = 0;
  for (const auto* c : loop.All(Kind::kJointCommand)) {
    if (c->t_s < t_abort_s) continue;
    if (!first) first = &c->out;
    EXPECT_EQ(c->out.q_rad, first->q_rad) << c->t_s;
    EXPECT_EQ(c->out.qd_radps, arm::JointVector::Zero()) << c->t_s;
    ++held;
  }
  EXPECT_GT(held, 50);
  EXPECT_TRUE(loop.All(Kind::kCloseGripper).empty());
}

TEST(ArmControllerTest, WrenchTimeoutTripsAndHolds) {
  Loop loop = MovingAtHome();
  const double last_s = loop.t_s();
  loop.feed_wrench = false;
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kAborted, 0.2));
  const auto* aborted = loop.First(Phase::kAborted);
  // The watchdog ages once a period: it trips within a period of the timeout.
  EXPECT_NEAR(aborted->t_s - last_s, 0.050, 0.0015);
  EXPECT_EQ(aborted->out.status.reason, "wrench_timeout");
  EXPECT_NEAR(ValueIn(aborted->out.status.detail,
                      "wrench_timeout: no wrench for %lf s (wrench_timeout_s = 0.05 s)"),
              0.050, 0.0015);
  loop.RunFor(0.1);
  ExpectHeldFrom(loop, aborted->t_s);
}

TEST(ArmControllerTest, JointStateTimeoutTripsAndHolds) {
  Loop loop = MovingAtHome();
  loop.feed_joints = false;
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kAborted, 0.2));
  const auto* aborted = loop.First(Phase::kAborted);
  EXPECT_EQ(aborted->out.status.reason, "joint_state_timeout");
  EXPECT_NEAR(
      ValueIn(aborted->out.status.detail,
              "joint_state_timeout: no joint state for %lf s (joint_state_timeout_s = 0.05 s)"),
      0.050, 0.0015);
  loop.RunFor(0.1);
  ExpectHeldFrom(loop, aborted->t_s);
}

TEST(ArmControllerTest, ForceLimitTripsAndHolds) {
  Loop loop = MovingAtHome();
  // 20 N more on the sensor, along its z (the flange axis, about -z of the base at home).
  loop.alter = [](FakeArmPlant::Reading* r) { r->wrench_S[2] += 20.0; };
  loop.Step();
  EXPECT_EQ(loop.controller.phase(), Phase::kAborted);
  const Status& s = loop.First(Phase::kAborted)->out.status;
  EXPECT_EQ(s.reason, "force_limit");
  EXPECT_NEAR(ValueIn(s.detail, "force_limit: external force %lf N above force_limit_n = 15 N"),
              20.0, 0.1);
  const double t_abort = loop.t_s();
  loop.RunFor(0.1);
  ExpectHeldFrom(loop, t_abort);
}

TEST(ArmControllerTest, JointLimitTripsWithTheJointAndItsLimits) {
  Loop loop = MovingAtHome();
  const double upper = Model().upper_limits()[3];
  loop.alter = [&](FakeArmPlant::Reading* r) { r->q[3] = upper + 0.01; };
  loop.Step();
  EXPECT_EQ(loop.controller.phase(), Phase::kAborted);
  const Status& s = loop.First(Phase::kAborted)->out.status;
  EXPECT_EQ(s.reason, "joint_limit");
  EXPECT_EQ(s.detail, fmt::format("joint_limit: joint 4 at {:.4f} rad, outside [{:.4f}, {:.4f}]",
                                  upper + 0.01, Model().lower_limits()[3], upper));
}

// Tests the malformed inputs: a wrench that is not finite, a joint state that is not, and
// one the plugin could not decode; each aborts with its reason, and the first stays.
TEST(ArmControllerTest, MalformedInputsAbortWithTheirReasons) {
  {
    Loop loop = MovingAtHome();
    Wrench6 w = Wrench6::Zero();
    w[2] = std::nan("");
    loop.controller.OnWrench(loop.now_ns, w);
    loop.Collect();
    EXPECT_EQ(loop.LastStatus().reason, "bad_wrench");
    EXPECT_EQ(loop.LastStatus().detail,
              "bad_wrench: wrench is not finite: force [0, 0, nan] N, torque [0, 0, 0] N*m");
    // The first reason stays.
    loop.controller.OnJointStateRefused(loop.now_ns, "position_rad has 6 value(s)");
    loop.Collect();
    EXPECT_EQ(loop.controller.status().reason, "bad_wrench");
    const double t_abort = loop.t_s() + 5e-4;  // after the command of the last period
    loop.RunFor(0.1);
    ExpectHeldFrom(loop, t_abort);
  }
  {
    Loop loop = MovingAtHome();
    arm::JointVector q = arm::HomePosition();
    q[1] = std::nan("");
    loop.controller.OnJointState(loop.now_ns, loop.now_ns, q, std::nullopt);
    loop.Collect();
    EXPECT_EQ(loop.LastStatus().reason, "bad_joint_state");
    EXPECT_EQ(loop.LastStatus().detail.rfind(
                  "bad_joint_state: joint_states: position_rad is not finite: [", 0),
              0u)
        << loop.LastStatus().detail;
  }
  {
    Loop loop(AtHome());
    loop.RunFor(0.01);
    loop.controller.OnJointStateRefused(loop.now_ns, "name has 6 entries, expected 7 or none");
    loop.Collect();
    EXPECT_EQ(loop.LastStatus().phase, Phase::kAborted);
    EXPECT_EQ(loop.LastStatus().detail,
              "bad_joint_state: joint_states: name has 6 entries, expected 7 or none");
  }
}

// Tests ABORT, what is refused in ABORTED, and RESET back to IDLE at the measured position.
TEST(ArmControllerTest, AbortLatchesUntilReset) {
  Loop loop = MovingAtHome();
  loop.controller.OnCommand(loop.now_ns, 1, ArmController::Command::kAbort, "test");
  loop.Collect();
  EXPECT_EQ(loop.LastStatus().phase, Phase::kAborted);
  EXPECT_EQ(loop.LastStatus().reason, "abort_requested");
  EXPECT_EQ(loop.LastStatus().detail, "abort_requested: ABORT command: test");
  const double t_abort = loop.t_s() + 5e-4;  // after the command of the last period
  loop.RunFor(0.1);

  loop.controller.OnTrajectory(loop.now_ns, 2, Plan(arm::HomePosition(), arm::HomePosition()),
                               true);
  loop.Collect();
  EXPECT_EQ(loop.LastStatus().rejection,
            "aborted: trajectory while ABORTED (abort_requested): send a RESET command first");
  EXPECT_EQ(loop.LastStatus().rejected_stamp_ns, 2);
  loop.controller.OnGoal(loop.now_ns, Goal());
  loop.Collect();
  EXPECT_EQ(loop.LastStatus().rejection,
            "aborted: grasp goal while ABORTED (abort_requested): send a RESET command first");
  loop.controller.OnCommand(loop.now_ns, 3, ArmController::Command::kHold, "");
  loop.Collect();
  EXPECT_EQ(loop.LastStatus().rejection, "aborted: HOLD in ABORTED: nothing moves");
  loop.RunFor(0.1);
  ExpectHeldFrom(loop, t_abort);

  loop.controller.OnCommand(loop.now_ns, 4, ArmController::Command::kReset, "test");
  loop.Collect();
  EXPECT_EQ(loop.LastStatus().phase, Phase::kIdle);
  EXPECT_EQ(loop.LastStatus().reason, "");
  EXPECT_EQ(loop.LastStatus().detail, "RESET (test): holding the measured position");
  loop.Step();
  EXPECT_EQ(loop.LastCommand().q_rad, loop.plant.records.back().q);
}

// Tests the RESETs that are refused: before the streams, while they are stale, while
// the arm moves.
TEST(ArmControllerTest, RefusesAResetItCannotHonour) {
  {
    ArmController c = MakeController();
    c.OnCommand(Ns(0.001), 5, ArmController::Command::kReset, "");
    EXPECT_EQ(c.status().rejection, "not_ready: RESET before the first joint state and wrench");
  }
  {
    Loop loop = MovingAtHome();
    loop.feed_wrench = false;
    ASSERT_TRUE(loop.RunUntilPhase(Phase::kAborted, 0.2));
    loop.RunFor(0.02);
    loop.controller.OnCommand(loop.now_ns, 6, ArmController::Command::kReset, "");
    loop.Collect();
    EXPECT_NEAR(ValueIn(loop.LastStatus().rejection,
                        "not_ready: RESET refused: last wrench %lf s ago, last joint state 0.001 "
                        "s ago"),
                0.070, 0.0015);
    EXPECT_EQ(loop.controller.phase(), Phase::kAborted);
  }
  {
    Loop loop = MovingAtHome();
    loop.controller.OnCommand(loop.now_ns, 7, ArmController::Command::kReset, "");
    loop.Collect();
    EXPECT_EQ(loop.LastStatus().rejection, "busy: RESET while moving: send HOLD first");
    EXPECT_EQ(loop.controller.phase(), Phase::kTrajectory);
  }
}

// --- Refused commands ----------------------------------------------------------------

// Tests that commands before the streams are refused with not_ready.
TEST(ArmControllerTest, RefusesCommandsBeforeTheStreams) {
  ArmController c = MakeController();
  c.OnTrajectory(Ns(0.001), 11, Plan(arm::HomePosition(), arm::HomePosition()), true);
  EXPECT_EQ(c.status().rejection,
            "not_ready: trajectory before the first joint state and wrench: nothing to start from");
  EXPECT_EQ(c.status().rejected_stamp_ns, 11);
  c.OnGoal(Ns(0.001), Goal());
  EXPECT_EQ(c.status().rejection,
            "not_ready: grasp goal before the first joint state and wrench: nothing to start from");
  c.OnCommand(Ns(0.001), 12, ArmController::Command::kHold, "");
  EXPECT_EQ(c.status().rejection, "not_ready: HOLD in WAITING: nothing moves");
  c.OnTrajectoryRefused(Ns(0.001), 13, "points[0].position_rad has 6 value(s)");
  EXPECT_EQ(c.status().rejection.rfind("not_ready: trajectory before", 0), 0u);
  EXPECT_EQ(c.phase(), Phase::kWaiting);
}

// Tests the trajectories refused with bad_trajectory: one the plugin could not decode,
// one stamped too far ahead, one the follower cannot start; the arm keeps holding.
TEST(ArmControllerTest, RefusesBadTrajectories) {
  Loop loop(AtHome());
  loop.RunFor(0.01);
  auto refused = [&](const std::string& want) {
    loop.Collect();
    EXPECT_EQ(loop.LastStatus().rejection.rfind(want, 0), 0u) << loop.LastStatus().rejection;
    EXPECT_EQ(loop.controller.phase(), Phase::kIdle);
  };
  loop.controller.OnTrajectoryRefused(loop.now_ns, 21, "points[0].position_rad has 6 value(s)");
  refused("bad_trajectory: points[0].position_rad has 6 value(s)");
  EXPECT_EQ(loop.LastStatus().rejected_stamp_ns, 21);
  loop.controller.OnTrajectory(loop.now_ns, loop.now_ns + Ns(3.0),
                               Plan(arm::HomePosition(), arm::HomePosition()), true);
  refused(
      "bad_trajectory: stamped 3.000 s in the future (max_trajectory_delay_s = 2 s): a clock of "
      "another source?");
  arm::JointVector far = arm::HomePosition();
  far[2] += 0.2;
  loop.controller.OnTrajectory(loop.now_ns, 23, {{0.0, far, arm::JointVector::Zero()}}, false);
  refused(
      "bad_trajectory: the first point (t = 0) is 0.2000 rad from the commanded position at "
      "joint 3");
  loop.RunFor(0.05);
  EXPECT_EQ(loop.LastCommand().q_rad, arm::HomePosition());
}

// Tests the goals refused with bad_goal, each with the value that is wrong.
TEST(ArmControllerTest, RefusesBadGoals) {
  auto flat = FakeArmPlant::Options();
  flat.q0 = FlatHandJoints(Eigen::Vector3d(0.55, 0.0, 0.003));  // {H} y along +x
  Loop aligned(flat);
  aligned.RunFor(0.01);
  auto refused = [&](ArmController::GraspGoal g, const std::string& want) {
    aligned.controller.OnGoal(aligned.now_ns, g);
    aligned.Collect();
    EXPECT_EQ(aligned.LastStatus().rejection.rfind("bad_goal: " + want, 0), 0u)
        << aligned.LastStatus().rejection;
    EXPECT_EQ(aligned.LastStatus().rejected_stamp_ns, g.stamp_ns);
    EXPECT_EQ(aligned.controller.phase(), Phase::kIdle);
  };
  ArmController::GraspGoal g = Goal();
  g.frame_id = "camera";
  refused(g, "approach_axis is in frame 'camera'; the controller works in 'base'");
  g = Goal(2.0);
  refused(g, "approach_axis [1, 0, 0] and alignment_angle_rad 2 must be finite, |alpha| <= pi/2");
  g = Goal();
  g.approach_axis = Eigen::Vector3d::UnitZ();
  refused(g, "approach_axis [0, 0, 1] is zero or along the table normal");
  g = Goal();
  g.approach_axis = Eigen::Vector3d::UnitY();
  refused(g, "the hand's approach axis ({H} y) is 90.0 deg from the goal's");
  g = Goal();
  g.object_distance_m = -0.01;
  refused(g,
          "object_distance_m -0.01 (the scoop edge to the object's near face) must be finite "
          "and >= 0");
  // And the same goal with a good distance is taken, the goal's distance said.
  g.object_distance_m = 0.09;
  aligned.controller.OnGoal(aligned.now_ns, g);
  aligned.Collect();
  EXPECT_EQ(aligned.controller.phase(), Phase::kBias);
  EXPECT_NE(aligned.LastStatus().detail.find("object 0.0900 m ahead (the goal's)"),
            std::string::npos)
      << aligned.LastStatus().detail;
}

// Tests that a goal preempts a trajectory, and a trajectory a grasp.
TEST(ArmControllerTest, ANewCommandPreemptsTheOneRunning) {
  FakeArmPlant::Options o;
  o.q0 = FlatHandJoints(Eigen::Vector3d(0.55, 0.0, 0.003));  // the scoop 2 cm up
  Loop loop(o);
  loop.RunFor(0.01);
  arm::JointVector q1 = o.q0;
  q1[6] += 0.02;  // turns the hand 1 degree: still aligned with +x
  loop.controller.OnTrajectory(loop.now_ns, 31, Plan(o.q0, q1), true);
  loop.RunFor(0.05);
  loop.controller.OnGoal(loop.now_ns, Goal());
  loop.Collect();
  EXPECT_EQ(loop.controller.phase(), Phase::kBias);
  EXPECT_EQ(loop.LastStatus().command_stamp_ns, 42);
  loop.RunFor(0.7);
  EXPECT_EQ(loop.controller.phase(), Phase::kDescend);
  loop.controller.OnTrajectory(loop.now_ns, 32, Plan(loop.LastCommand().q_rad, o.q0), true);
  loop.Collect();
  EXPECT_EQ(loop.controller.phase(), Phase::kTrajectory);
  EXPECT_EQ(loop.LastStatus().command_stamp_ns, 32);
  ASSERT_TRUE(loop.RunUntilPhase(Phase::kHold, 2.0));
  EXPECT_TRUE(loop.All(Kind::kCloseGripper).empty());
}

}  // namespace
}  // namespace ssg::control
