// ssg.sim.mujoco through its real .so, in executors on the simulation clock (lock-step)
// and on the wall clock (real-time), on the test's private DDS domain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <thread>

#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/msgs/types.h"
#include "ssg/perception/object_catalog.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg {
namespace {

using test_support::TestDomain;

constexpr int64_t kMs = 1'000'000;
const std::vector<double> kHome = {0.0, 0.0, 0.0, -1.69, 0.0, 1.46, 0.76};

std::unique_ptr<Component> MakeSim(const std::string& scene = "three_objects.yaml") {
  auto sim = test_support::MakePlugin(SSG_SIM_PLUGIN, "ssg.sim.mujoco");
  sim->mutable_parameters().Set("objects_file", std::string(SSG_THESIS_OBJECTS));
  sim->mutable_parameters().Set("scene_file", std::string(SSG_SCENES_DIR) + "/" + scene);
  sim->mutable_parameters().Set("camera_rate_hz", 0.0);
  return sim;
}

Executor::Options Opts(Clock::Source clock, double run_for_s, const std::string& name = "test") {
  Executor::Options o;
  o.process_name = name;
  o.domain_id = TestDomain();
  o.clock = clock;
  o.run_for_s = run_for_s;
  return o;
}

struct Stamped {
  int64_t stamp_ns;
  std::vector<double> values;
};

// What a probe saw of the simulator's outputs.
struct Records {
  std::vector<Stamped> joints, wrench, servo, clouds, objects, ticks;
  std::vector<std::string> names, object_names;
  std::string wrench_frame;
  std::vector<float> last_cloud;  // xyz_m of the latest cloud
};

// Listens to every output of the simulator and, from a 1 kHz periodic (on the process
// clock), runs a script that may send commands.
class Probe final : public Component {
 public:
  using Script = std::function<void(Probe&, int64_t now_ns)>;

  explicit Probe(Script script = {}) : script_(std::move(script)) {
    DeclareInput<ssg_msgs_JointState>(
        "joint_states", Qos::Reliable(10), [this](const ssg_msgs_JointState& m, const SampleInfo&) {
          std::vector<double> v(m.position_rad._buffer, m.position_rad._buffer + m.position_rad._length);
          v.insert(v.end(), m.velocity_radps._buffer, m.velocity_radps._buffer + m.velocity_radps._length);
          rec.joints.push_back({m.header.stamp_ns, v});
          if (rec.names.empty()) {
            for (uint32_t i = 0; i < m.name._length; ++i) rec.names.push_back(m.name._buffer[i]);
          }
        });
    DeclareInput<ssg_msgs_Wrench>(
        "wrench", Qos::Reliable(10), [this](const ssg_msgs_Wrench& m, const SampleInfo&) {
          rec.wrench.push_back({m.header.stamp_ns,
                            {m.force_n.x, m.force_n.y, m.force_n.z, m.torque_nm.x, m.torque_nm.y,
                             m.torque_nm.z}});
          rec.wrench_frame = m.header.frame_id;
        });
    DeclareInput<ssg_msgs_ServoStatus>(
        "servo_status", Qos::Reliable(10), [this](const ssg_msgs_ServoStatus& m, const SampleInfo&) {
          rec.servo.push_back({m.header.stamp_ns,
                           {m.finger_position_rad, m.finger_load_nm, m.scoop_position_rad,
                            m.scoop_load_nm}});
        });
    DeclareInput<ssg_msgs_PointCloud>(
        "cloud", Qos::Reliable(2), [this](const ssg_msgs_PointCloud& m, const SampleInfo&) {
          size_t valid = 0;
          for (uint32_t i = 2; i < m.xyz_m._length; i += 3) valid += !std::isnan(m.xyz_m._buffer[i]);
          rec.clouds.push_back({m.header.stamp_ns,
                            {double(m.width), double(m.height), double(m.xyz_m._length), double(valid)}});
          rec.last_cloud.assign(m.xyz_m._buffer, m.xyz_m._buffer + m.xyz_m._length);
        });
    DeclareInput<ssg_msgs_ObjectStates>(
        "object_states", Qos::Reliable(10), [this](const ssg_msgs_ObjectStates& m, const SampleInfo&) {
          std::vector<double> v;
          rec.object_names.clear();
          for (uint32_t i = 0; i < m.objects._length; ++i) {
            const auto& o = m.objects._buffer[i];
            rec.object_names.push_back(o.name);
            v.insert(v.end(), {o.pose.position_m.x, o.pose.position_m.y, o.pose.position_m.z});
          }
          rec.objects.push_back({m.header.stamp_ns, v});
        });
    joint_command_ = &DeclareOutput<ssg_msgs_JointState>("joint_command", Qos::Reliable(10));
    servo_command_ = &DeclareOutput<ssg_msgs_ServoCommand>("servo_command", Qos::Reliable(10));
    finger_setting_ = &DeclareOutput<ssg_msgs_GraspConfiguration>("finger_setting", Qos::Reliable(10));
    capture_ = &DeclareOutput<ssg_core_Blob>("capture", Qos::Reliable(10));
    DeclarePeriodic("tick", 1000.0, [this] {
      const int64_t now = NowNs();
      // What this process knows at its tick: the newest joint state's stamp.
      rec.ticks.push_back({now, {rec.joints.empty() ? -1.0 : double(rec.joints.back().stamp_ns)}});
      if (script_) script_(*this, now);
    });
  }

  void SendJoints(std::vector<double> q, std::vector<double> qd = {},
                  std::vector<std::string> joint_names = {}) {
    std::vector<char*> n;
    for (std::string& s : joint_names) n.push_back(s.data());
    ssg_msgs_JointState m{};
    dds::Borrow(m.header.frame_id, empty_);
    dds::Borrow(m.name, n);
    dds::Borrow(m.position_rad, q);
    dds::Borrow(m.velocity_radps, qd);
    joint_command_->Publish(m);
  }
  void SendServos(double finger_goal, double finger_limit, double scoop_goal, double scoop_limit) {
    ssg_msgs_ServoCommand m{};
    dds::Borrow(m.header.frame_id, empty_);
    m.finger_goal_rad = finger_goal;
    m.finger_torque_limit_nm = finger_limit;
    m.scoop_goal_rad = scoop_goal;
    m.scoop_torque_limit_nm = scoop_limit;
    servo_command_->Publish(m);
  }
  void SendFingers(const std::string& name, double left, double right) {
    ssg_msgs_GraspConfiguration m{};
    dds::Borrow(m.header.frame_id, empty_);
    dds::Borrow(m.name, name);
    m.theta_left_rad = left;
    m.theta_right_rad = right;
    finger_setting_->Publish(m);
  }

  void Capture() {
    ssg_core_Blob m{};
    dds::Borrow(m.header.frame_id, empty_);
    capture_->Publish(m);
  }

  Records rec;

 private:
  Script script_;
  Output<ssg_core_Blob>* capture_;
  Output<ssg_msgs_JointState>* joint_command_;
  Output<ssg_msgs_ServoCommand>* servo_command_;
  Output<ssg_msgs_GraspConfiguration>* finger_setting_;
  std::string empty_;
};

struct SimRun {
  int exit_code = -1;
  std::vector<Executor::ComponentStats> stats;
  Records rec;
};

// Runs the simulator and a probe (after it, or before it) in one process for
// `run_for_s` on `clock`.
SimRun RunSim(std::unique_ptr<Component> sim, double run_for_s, Probe::Script script = {},
              Clock::Source clock = Clock::Source::kSim, bool sim_first = false) {
  Executor ex(Opts(clock, run_for_s));
  auto probe = std::make_unique<Probe>(std::move(script));
  Probe* p = probe.get();
  if (sim_first) ex.Add(std::move(sim), "world", "ssg.sim.mujoco");
  ex.Add(std::move(probe), "probe", "test.probe");
  if (!sim_first) ex.Add(std::move(sim), "world", "ssg.sim.mujoco");
  SimRun r;
  r.exit_code = ex.Run();
  r.stats = ex.stats();
  r.rec = p->rec;  // the executor owns the probe
  return r;
}

std::string Failure(const SimRun& r) {
  std::string f;
  for (const auto& s : r.stats) f += s.failure;
  return f;
}

bool BitEqual(const std::vector<Stamped>& a, const std::vector<Stamped>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].stamp_ns != b[i].stamp_ns || a[i].values.size() != b[i].values.size()) return false;
    if (std::memcmp(a[i].values.data(), b[i].values.data(), a[i].values.size() * sizeof(double)) != 0)
      return false;
  }
  return true;
}

// Tests that, alone in a sim-clock process, the simulator advances one control period
// per acknowledgement of its own executor: joint states, wrench and servo status at
// every millisecond of simulated time, none skipped, and a periodic of the same
// process sees, at each tick, the state of that very instant.
TEST(MujocoSimTest, AloneInLockStepPublishesEveryPeriodAndDrivesTheClock) {
  const SimRun r = RunSim(MakeSim(), 0.05);
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  const Records& p = r.rec;
  ASSERT_EQ(p.joints.size(), 50u);
  for (size_t i = 0; i < p.joints.size(); ++i) {
    EXPECT_EQ(p.joints[i].stamp_ns, static_cast<int64_t>(i + 1) * kMs) << i;
    ASSERT_EQ(p.joints[i].values.size(), 14u);
    for (double v : p.joints[i].values) EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_EQ(p.wrench.size(), 50u);
  EXPECT_EQ(p.servo.size(), 50u);
  EXPECT_EQ(p.wrench_frame, "ft_sensor");
  ASSERT_EQ(p.names.size(), 7u);
  EXPECT_EQ(p.names[0], "iiwa_joint_1");
  EXPECT_EQ(p.names[6], "iiwa_joint_7");
  // The arm holds q_home.
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(p.joints.back().values[j], kHome[j], 0.01) << j;
  // Every tick k of the 1 kHz periodic came after the sensors of step k.
  ASSERT_EQ(p.ticks.size(), 50u);
  for (const Stamped& t : p.ticks) EXPECT_EQ(static_cast<int64_t>(t.values[0]), t.stamp_ns);
  // At rest the sensor reads the tool's weight: mostly along the gravity, a few newtons.
  const std::vector<double>& w = p.wrench.back().values;
  const double f = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  EXPECT_GT(f, 3.0);
  EXPECT_LT(f, 15.0);
}

// Tests the start barrier: listed before the probe, the simulator is activated first,
// yet the probe (activated after it) sees the very first step, as every component of
// every sim-clock process does.
TEST(MujocoSimTest, StartBarrierWaitsForComponentsActivatedAfterIt) {
  const SimRun r = RunSim(MakeSim(), 0.01, {}, Clock::Source::kSim, /*sim_first=*/true);
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  ASSERT_EQ(r.rec.joints.size(), 10u);
  EXPECT_EQ(r.rec.joints.front().stamp_ns, 1 * kMs);
  ASSERT_EQ(r.rec.ticks.size(), 10u);
  for (const Stamped& t : r.rec.ticks) EXPECT_EQ(static_cast<int64_t>(t.values[0]), t.stamp_ns);
}

// A script exercising every command input: a joint-1 target at 10 ms with
// feed-forward, the finger servo winding at 20 ms.
void Commands(Probe& p, int64_t now) {
  if (now == 10 * kMs) {
    std::vector<double> q = kHome;
    q[0] += 0.05;
    p.SendJoints(q, {0.5, 0, 0, 0, 0, 0, 0});
  }
  if (now == 20 * kMs) p.SendServos(2.0, 1.0, 0.0, 0.5);
}

// Tests determinism: the same seed gives the same joint states, wrench (with noise) and
// servo status to the bit; another seed another wrench noise.
TEST(MujocoSimTest, SameSeedSameRunToTheBit) {
  auto make = [](int64_t seed) {
    auto sim = MakeSim();
    sim->mutable_parameters().Set("seed", seed);
    sim->mutable_parameters().Set("ft_noise_n", 0.05);
    return sim;
  };
  const SimRun a = RunSim(make(3), 0.06, Commands);
  const SimRun b = RunSim(make(3), 0.06, Commands);
  const SimRun c = RunSim(make(4), 0.06, Commands);
  ASSERT_EQ(a.exit_code, 0) << Failure(a);
  ASSERT_EQ(a.rec.joints.size(), 60u);
  EXPECT_TRUE(BitEqual(a.rec.joints, b.rec.joints));
  EXPECT_TRUE(BitEqual(a.rec.wrench, b.rec.wrench));
  EXPECT_TRUE(BitEqual(a.rec.servo, b.rec.servo));
  EXPECT_FALSE(BitEqual(a.rec.wrench, c.rec.wrench)) << "the seed must reach the noise";
  // The commands did something: joint 1 moved, the finger motor wound.
  EXPECT_GT(a.rec.joints.back().values[0], 0.005);
  EXPECT_GT(a.rec.servo.back().values[0], 0.01);
}

// Tests the lock-step latency: a command sent at the tick of t = 10 ms is applied in
// the step 10 -> 11 ms, never earlier or later: the states up to 10 ms equal a run
// without it, the state at 11 ms does not.
TEST(MujocoSimTest, CommandOfTickKActsInStepKToKPlusOne) {
  const SimRun base = RunSim(MakeSim(), 0.015);
  const SimRun cmd = RunSim(MakeSim(), 0.015, Commands);
  ASSERT_EQ(base.rec.joints.size(), 15u);
  ASSERT_EQ(cmd.rec.joints.size(), 15u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(std::memcmp(base.rec.joints[i].values.data(), cmd.rec.joints[i].values.data(),
                          14 * sizeof(double)),
              0)
        << "t = " << i + 1 << " ms";
  }
  EXPECT_EQ(cmd.rec.joints[10].stamp_ns, 11 * kMs);
  EXPECT_GT(cmd.rec.joints[10].values[7], base.rec.joints[10].values[7] + 1e-4)
      << "joint 1 velocity at 11 ms";
}

// Tests that malformed commands are refused with a warning naming the topic and the
// field, and change nothing: the run equals one with the valid commands only, to the bit.
TEST(MujocoSimTest, MalformedCommandsAreRefusedAndThePreviousOneStays) {
  auto bad = [](Probe& p, int64_t now) {
    Commands(p, now);
    const double nan = std::nan("");
    std::vector<double> q = kHome;
    if (now == 12 * kMs) {
      q[1] = nan;
      p.SendJoints(q);
    }
    if (now == 13 * kMs) p.SendJoints({0.1, 0.2, 0.3});
    if (now == 14 * kMs) {
      p.SendJoints(q, {}, {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3", "iiwa_joint_4",
                           "elbow", "iiwa_joint_6", "iiwa_joint_7"});
    }
    if (now == 15 * kMs) p.SendJoints(kHome, {0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0, 0});
    if (now == 22 * kMs) p.SendServos(nan, 1.0, 0.0, 0.5);
    if (now == 23 * kMs) p.SendServos(2.0, -1.0, 0.0, 0.5);
    if (now == 24 * kMs) p.SendFingers("C?", nan, 0.0);
  };
  const SimRun good = RunSim(MakeSim(), 0.03, Commands);
  testing::internal::CaptureStderr();
  const SimRun r = RunSim(MakeSim(), 0.03, bad);
  const std::string log = testing::internal::GetCapturedStderr();
  ASSERT_EQ(r.exit_code, 0) << Failure(r) << log;
  EXPECT_TRUE(BitEqual(good.rec.joints, r.rec.joints));
  EXPECT_TRUE(BitEqual(good.rec.servo, r.rec.servo));
  for (const char* text :
       {"joint_command (topic 'joint_command'): refused: position_rad[1] (iiwa_joint_2) is NaN",
        "position_rad has 3 value(s), expected 7", "name[4] 'elbow' is not a joint of the arm",
        "velocity_radps[2] (iiwa_joint_3) is inf",
        "servo_command (topic 'servo_command'): refused: finger_goal_rad is NaN",
        "a torque limit is negative", "finger_setting (topic 'finger_setting'): refused",
        "the previous command stays"}) {
    EXPECT_NE(log.find(text), std::string::npos) << "missing: " << text << "\n" << log;
  }
}

// Tests the finger_setting input: C3 turns the dovetails while the hand is open.
TEST(MujocoSimTest, FingerSettingTurnsTheDovetails) {
  testing::internal::CaptureStderr();
  const SimRun r = RunSim(MakeSim(), 0.01, [](Probe& p, int64_t now) {
    if (now == 2 * kMs) p.SendFingers("C3", M_PI / 2, -M_PI / 2);
  });
  const std::string log = testing::internal::GetCapturedStderr();
  ASSERT_EQ(r.exit_code, 0) << Failure(r) << log;
  EXPECT_NE(log.find("finger setting C3"), std::string::npos) << log;
  EXPECT_EQ(log.find("refused"), std::string::npos) << log;
}

// Tests the camera: frames at camera_rate_hz of simulated time (the first at the first
// step), organized Kinect-sized, most pixels on the table; ground truth at its rate with
// the scene's objects where the scene put them.
TEST(MujocoSimTest, CameraAndGroundTruthAtTheirRatesOfSimulatedTime) {
  auto sim = MakeSim();
  sim->mutable_parameters().Set("camera_rate_hz", 20.0);
  sim->mutable_parameters().Set("ground_truth_rate_hz", 100.0);
  const SimRun r = RunSim(std::move(sim), 0.1);
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  const Records& p = r.rec;
  ASSERT_EQ(p.clouds.size(), 3u);
  EXPECT_EQ(p.clouds[0].stamp_ns, 1 * kMs);
  EXPECT_EQ(p.clouds[1].stamp_ns, 50 * kMs);
  EXPECT_EQ(p.clouds[2].stamp_ns, 100 * kMs);
  EXPECT_EQ(p.clouds[0].values[0], 512);
  EXPECT_EQ(p.clouds[0].values[1], 424);
  EXPECT_EQ(p.clouds[0].values[2], 3 * 512 * 424);
  EXPECT_GT(p.clouds[0].values[3], 0.4 * 512 * 424) << "valid points";

  ASSERT_EQ(p.objects.size(), 11u);  // 1, 10, 20, ... 100 ms
  EXPECT_EQ(p.objects[0].stamp_ns, 1 * kMs);
  EXPECT_EQ(p.objects[1].stamp_ns, 10 * kMs);
  EXPECT_EQ(p.objects.back().stamp_ns, 100 * kMs);
  const perception::ObjectCatalog catalog = perception::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  const perception::Scene scene =
      perception::Scene::Load(std::string(SSG_SCENES_DIR) + "/three_objects.yaml", catalog);
  ASSERT_EQ(p.object_names.size(), scene.objects.size());
  const std::vector<double>& last = p.objects.back().values;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_EQ(p.object_names[i], scene.objects[i].object);
    EXPECT_NEAR(last[3 * i], scene.objects[i].x_m, 0.005) << p.object_names[i];
    EXPECT_NEAR(last[3 * i + 1], scene.objects[i].y_m, 0.005) << p.object_names[i];
    const double h = catalog.Get(scene.objects[i].object).size_m.z();
    EXPECT_NEAR(last[3 * i + 2], scene.table.top_z_m + h / 2, 0.005) << p.object_names[i];
  }
}

std::vector<int64_t> CloudStamps(const Records& p) {
  std::vector<int64_t> out;
  for (const Stamped& c : p.clouds) out.push_back(c.stamp_ns);
  return out;
}

// Tests capture on demand: with camera_rate_hz 0 there is no frame until one is asked
// for, and a request sent at the tick of t_k gives one frame stamped t_k+1 (the next
// step), however many requests that tick sent.
TEST(MujocoSimTest, CaptureRendersOneFrameAtTheNextStepWithoutARate) {
  const SimRun r = RunSim(MakeSim(), 0.05, [](Probe& p, int64_t now) {
    if (now == 10 * kMs) p.Capture();
    if (now == 30 * kMs) {
      p.Capture();
      p.Capture();
    }
  });
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  EXPECT_EQ(CloudStamps(r.rec), (std::vector<int64_t>{11 * kMs, 31 * kMs}));
  ASSERT_EQ(r.rec.clouds.size(), 2u);
  EXPECT_EQ(r.rec.clouds[0].values[2], 3 * 512 * 424);
  EXPECT_GT(r.rec.clouds[0].values[3], 0.4 * 512 * 424) << "valid points";
}

// Tests that a request while streaming adds one frame at the next step and leaves the
// periodic frames where they were.
TEST(MujocoSimTest, CaptureForcesAFrameWhileStreaming) {
  auto sim = MakeSim();
  sim->mutable_parameters().Set("camera_rate_hz", 20.0);
  const SimRun r = RunSim(std::move(sim), 0.1, [](Probe& p, int64_t now) {
    if (now == 20 * kMs || now == 49 * kMs) p.Capture();
  });
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  // 50 ms: the periodic frame is the requested one.
  EXPECT_EQ(CloudStamps(r.rec), (std::vector<int64_t>{1 * kMs, 21 * kMs, 50 * kMs, 100 * kMs}));
}

// The cloud of the first step, without noise, cast with `caster`.
std::vector<float> FirstCloud(const std::string& caster) {
  auto sim = MakeSim();
  sim->mutable_parameters().Set("camera_caster", caster);
  sim->mutable_parameters().Set("noise", false);
  const int64_t t0 = Clock::MonotonicNowNs();
  const SimRun r = RunSim(std::move(sim), 0.002, [](Probe& p, int64_t now) {
    if (now == 1 * kMs) p.Capture();
  });
  EXPECT_EQ(r.exit_code, 0) << Failure(r);
  EXPECT_EQ(r.rec.clouds.size(), 1u) << caster;
  std::printf("camera_caster %s: run with one frame %.0f ms wall (world construction included)\n",
              caster.c_str(), (Clock::MonotonicNowNs() - t0) * 1e-6);
  return r.rec.last_cloud;
}

// Tests that the two casters of camera_caster render the same cell: the analytic
// snapshot (default) and mj_ray per pixel agree pixel by pixel to 1 mm (returns and
// depths), without noise.
TEST(MujocoSimTest, AnalyticAndMujocoCastersRenderTheSameFrame) {
  const std::vector<float> a = FirstCloud("analytic");
  const std::vector<float> b = FirstCloud("mujoco");
  ASSERT_EQ(a.size(), 3u * 512 * 424);
  ASSERT_EQ(b.size(), a.size());
  size_t valid = 0, differ = 0;
  for (size_t i = 2; i < a.size(); i += 3) {
    const bool ha = !std::isnan(a[i]), hb = !std::isnan(b[i]);
    valid += hb;
    differ += ha != hb || (ha && std::abs(a[i] - b[i]) > 1e-3f);
  }
  EXPECT_GT(valid, 0.4 * 512 * 424);
  EXPECT_LE(differ, valid / 10000) << differ << " of " << valid << " pixels differ";
}

// A second process on the simulation clock (an executor with its own participant).
struct Follower {
  explicit Follower(const std::string& name) : ex(Opts(Clock::Source::kSim, 0, name)) {
    auto probe = std::make_unique<Probe>();
    p = probe.get();
    ex.Add(std::move(probe), "follower_probe", "test.probe");
    thread = std::thread([this] { code = ex.Run(); });
  }
  void Stop() {
    ex.Stop(0, "test done");
    thread.join();
  }
  Executor ex;
  Probe* p = nullptr;
  std::thread thread;
  int code = -1;
};

// Tests the barrier with two sim-clock processes: the simulator waits for both
// acknowledgements, so the other process runs every one of its 1 kHz ticks and sees,
// at each, the joint state of that instant: as the simulator's own process does.
TEST(MujocoSimTest, TwoSimClockProcessesStepTogether) {
  Follower other("follower");
  auto sim = MakeSim();
  sim->mutable_parameters().Set("wait_for_clock_readers", int64_t{2});
  const SimRun r = RunSim(std::move(sim), 0.1);
  // The follower may still be processing the last step.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  other.Stop();
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  ASSERT_EQ(r.rec.joints.size(), 100u);
  const std::vector<Stamped>& ticks = other.p->rec.ticks;
  ASSERT_GE(ticks.size(), 99u);
  ASSERT_LE(ticks.size(), 100u);
  // The follower's joint-state reader may match the simulator's writer a step after its
  // clock reader did (discovery is per topic), so its very first tick can come before
  // any joint state; from the first joint state on, every tick sees that instant's.
  size_t first = 0;
  while (first < ticks.size() && ticks[first].values[0] < 0) ++first;
  ASSERT_LE(first, 2u) << "no joint state at the follower's first " << first << " ticks";
  for (size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_EQ(ticks[i].stamp_ns, static_cast<int64_t>(i + 1) * kMs);
    if (i >= first) {
      EXPECT_EQ(static_cast<int64_t>(ticks[i].values[0]), ticks[i].stamp_ns) << "tick " << i;
    }
  }
  EXPECT_GE(other.p->rec.joints.size() + first, ticks.size());
}

// Tests the stall warning: a reader of "clock" that never acknowledges (a bare DDS
// reader here; `ssg echo clock` in life) holds the barrier, and the simulator says so.
TEST(MujocoSimTest, StalledBarrierIsReportedWithWhoAcknowledged) {
  dds::Participant participant(TestDomain());
  dds::Entity topic = dds::CreateTopic(participant, &ssg_core_Clock_desc, "clock");
  dds::Entity reader = dds::CreateReader(participant, topic.get(), Qos::Reliable(100));
  auto sim = MakeSim();
  sim->mutable_parameters().Set("wait_for_clock_readers", int64_t{2});
  sim->mutable_parameters().Set("ack_timeout_s", 0.3);
  Executor ex(Opts(Clock::Source::kSim, 0));
  ex.Add(std::move(sim), "world", "ssg.sim.mujoco");
  testing::internal::CaptureStderr();
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    ex.Stop(0, "test done");
  });
  EXPECT_EQ(ex.Run(), 0);
  stopper.join();
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("lock-step stalled"), std::string::npos) << log;
  EXPECT_NE(log.find("1 of 2 reader(s) of 'clock' acknowledged (test)"), std::string::npos) << log;
  EXPECT_NE(log.find("at step 0"), std::string::npos) << log;
  EXPECT_GT(ex.clock().NowNs(), 0) << "the start barrier's clock";
  EXPECT_LT(ex.clock().NowNs(), 1 * kMs) << "no step without every acknowledgement";
}

// Tests that a reader of "clock" that goes away leaves the barrier: held at the start
// by a second reader that never acknowledges, the simulator goes on once that reader is
// deleted (a killed process's reader goes the same way when its lease expires), instead
// of waiting for it forever.
TEST(MujocoSimTest, ClockReaderThatGoesAwayLeavesTheBarrier) {
  auto participant = std::make_unique<dds::Participant>(TestDomain());
  dds::Entity topic = dds::CreateTopic(*participant, &ssg_core_Clock_desc, "clock");
  dds::Entity reader = dds::CreateReader(*participant, topic.get(), Qos::Reliable(100));
  auto sim = MakeSim();
  sim->mutable_parameters().Set("wait_for_clock_readers", int64_t{2});
  Executor ex(Opts(Clock::Source::kSim, 0));
  ex.Add(std::move(sim), "world", "ssg.sim.mujoco");
  testing::internal::CaptureStderr();
  int64_t held_ns = -1;
  std::thread remover([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    held_ns = ex.clock().NowNs();
    reader.reset();
    topic.reset();
    participant.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    ex.Stop(0, "test done");
  });
  EXPECT_EQ(ex.Run(), 0);
  remover.join();
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_LT(held_ns, 1 * kMs) << "held at the start barrier while the reader was there";
  EXPECT_NE(log.find("1 of 2 reader(s) of 'clock' went away while step 0 waited"),
            std::string::npos)
      << log;
  // 1 s of wall time alone: hundreds of steps at least, even on a loaded machine.
  EXPECT_GT(ex.clock().NowNs(), 100 * kMs) << log;
}

// Tests the real-time mode: on the wall clock, one period per tick of a 1 kHz periodic,
// the state stamped on the wall clock, "clock" still published for sim-clock followers.
TEST(MujocoSimTest, RealTimeModeStepsOnTheWallClock) {
  Follower follower("follower");
  auto sim = MakeSim();
  sim->mutable_parameters().Set("mode", std::string("realtime"));
  const int64_t t0 = Clock::WallNowNs();
  const SimRun r = RunSim(std::move(sim), 0.5, {}, Clock::Source::kWall);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last clocks in flight
  follower.Stop();
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  const Records& p = r.rec;
  // 500 periods, fewer on a loaded machine (a late tick runs once).
  EXPECT_GE(p.joints.size(), 250u);
  EXPECT_LE(p.joints.size(), 501u);
  ASSERT_FALSE(p.joints.empty());
  EXPECT_GE(p.joints.front().stamp_ns, t0);
  EXPECT_GE(follower.ex.clock().NowNs(), static_cast<int64_t>(p.joints.size() - 5) * kMs);
  EXPECT_LE(follower.ex.clock().NowNs(), static_cast<int64_t>(p.joints.size() + 1) * kMs);
}

// Tests that bad parameters and a wrong process clock fail configure with a message
// naming what to change.
TEST(MujocoSimTest, BadParametersFailWithTheirNames) {
  struct Case {
    std::function<void(Component&)> set;
    Clock::Source clock;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {[](Component& c) { c.mutable_parameters().Set("control_rate_hz", 300.0); },
       Clock::Source::kSim, "parameter 'control_rate_hz': 300 Hz is not a whole number"},
      {[](Component& c) { c.mutable_parameters().Set("objects_file", std::string()); },
       Clock::Source::kSim, "parameter 'objects_file' is required"},
      {[](Component& c) { c.mutable_parameters().Set("ground_truth_rate_hz", 2000.0); },
       Clock::Source::kSim, "parameter 'ground_truth_rate_hz'"},
      {[](Component& c) {
         std::vector<double> q = kHome;
         q[3] = -2.5;  // beyond -120 deg
         c.mutable_parameters().Set("q_initial_rad", q);
       },
       Clock::Source::kSim, "parameter 'q_initial_rad'"},
      {[](Component& c) { c.mutable_parameters().Set("scene_file", std::string("/nonexistent.yaml")); },
       Clock::Source::kSim, "parameter 'scene_file': /nonexistent.yaml: cannot open file"},
      {[](Component& c) {
         c.mutable_parameters().Set("x_base_camera", std::vector<double>{1, 0, 0.5, 0, 0, 0, 0});
       },
       Clock::Source::kSim, "parameter 'x_base_camera'"},
      {[](Component&) {}, Clock::Source::kWall, "set 'clock: sim' on the process"},
      {[](Component& c) { c.mutable_parameters().Set("mode", std::string("realtime")); },
       Clock::Source::kSim, "set 'clock: wall' on its process"},
      {[](Component& c) { c.FindPort("clock")->set_topic("sim/clock"); }, Clock::Source::kSim,
       "port 'clock' is remapped to 'sim/clock'"},
  };
  for (const Case& c : cases) {
    auto sim = MakeSim();
    c.set(*sim);
    Executor ex(Opts(c.clock, 5.0));
    ex.Add(std::move(sim), "world", "ssg.sim.mujoco");
    EXPECT_EQ(ex.Run(), 1) << c.expect;
    ASSERT_EQ(ex.stats().size(), 1u);
    EXPECT_NE(ex.stats()[0].failure.find(c.expect), std::string::npos)
        << "expected '" << c.expect << "' in: " << ex.stats()[0].failure;
  }
}

// Tests the default layout: without a scene file every catalog object is on the table,
// at rest after 0.2 s, at least 3 cm apart centre to centre and in front of the robot.
TEST(MujocoSimTest, WithoutSceneEveryCatalogObjectRestsOnTheTable) {
  auto sim = MakeSim();
  sim->mutable_parameters().Set("scene_file", std::string());
  sim->mutable_parameters().Set("ground_truth_rate_hz", 10.0);
  const SimRun r = RunSim(std::move(sim), 0.2);
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  const perception::ObjectCatalog catalog = perception::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  const Records& p = r.rec;
  ASSERT_EQ(p.object_names.size(), catalog.objects().size());
  const std::vector<double>& first = p.objects.front().values;
  const std::vector<double>& last = p.objects.back().values;
  for (size_t i = 0; i < catalog.objects().size(); ++i) {
    EXPECT_EQ(p.object_names[i], catalog.objects()[i].name);
    EXPECT_GT(last[3 * i], 0.4);
    EXPECT_LT(std::hypot(last[3 * i], last[3 * i + 1]), 0.9);
    EXPECT_NEAR(last[3 * i + 2], -0.02 + catalog.objects()[i].size_m.z() / 2, 0.005)
        << p.object_names[i];
    EXPECT_NEAR(last[3 * i], first[3 * i], 0.003) << p.object_names[i] << " drifted";
    EXPECT_NEAR(last[3 * i + 1], first[3 * i + 1], 0.003) << p.object_names[i] << " drifted";
  }
}

// Measures the lock-step rate with the DDS exchange (the simulator alone, its own
// executor acknowledging): not a benchmark, a floor that catches a broken barrier.
TEST(MujocoSimTest, LockStepRate) {
  const int64_t t0 = Clock::MonotonicNowNs();
  const SimRun r = RunSim(MakeSim(), 1.0);
  const double wall_s = (Clock::MonotonicNowNs() - t0) * 1e-9;
  ASSERT_EQ(r.exit_code, 0) << Failure(r);
  ASSERT_EQ(r.rec.joints.size(), 1000u);
  std::printf("lock-step: 1000 steps (1 s simulated, three objects, no camera) in %.3f s wall "
              "(with world construction): %.0f steps/s\n",
              wall_s, 1000 / wall_s);
  EXPECT_LT(wall_s, 10.0);
}

}  // namespace
}  // namespace ssg
