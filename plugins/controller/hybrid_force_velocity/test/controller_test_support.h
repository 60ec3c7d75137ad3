#pragma once

// What the controller plugin's tests drive it with: a lock-step simulation clock, the
// fake arm of ssg::control's tests (fake_arm_plant.h) as a component, senders and
// sinks. Everything runs in one ssg::Executor on the test's private DDS domain
// (TestDomain()), through the framework's loopback-only configuration.

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "fake_arm_plant.h"
#include "ssg/arm/robot_model.h"
#include "ssg/control/sensor_tool.h"
#include "ssg/framework/executor.h"
#include "ssg/msgs/types.h"
#include "ssg/msgs/views.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::controller::rig {

using control::fake_arm::kInf;

inline double Seconds(int64_t ns) { return ns * 1e-9; }

/// Drives an executor on Clock::Source::kSim in lock-step, as the simulator will: step
/// k + 1 (1 ms) is published on "clock" only after the process acknowledged step k on
/// "clock_ack". A waitset wakes the driver as soon as the acknowledgement arrives, so a
/// run goes several times faster than real time.
class LockStepClock {
 public:
  LockStepClock(Executor* ex, std::string process, int64_t step_ns = 1'000'000)
      : ex_(ex), process_(std::move(process)), step_ns_(step_ns) {
    thread_ = std::thread([this] { Run(); });
  }
  ~LockStepClock() { Finish(); }
  /// Stops stepping (call after Executor::Run returned).
  void Finish() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int64_t steps() const { return steps_; }

 private:
  void Run() {
    dds::Participant p(test_support::TestDomain());
    dds::Entity topic = dds::CreateTopic(p, &ssg_core_Clock_desc, "clock");
    dds::Entity w = dds::CreateWriter(p, topic.get(), Qos::Reliable(100));
    dds::Entity ack_topic = dds::CreateTopic(p, &ssg_core_ClockAck_desc, "clock_ack");
    dds::Entity r = dds::CreateReader(p, ack_topic.get(), Qos::Reliable(100));
    dds::Entity ws(dds_create_waitset(p.get()));
    dds::Entity rc(dds_create_readcondition(r.get(), DDS_ANY_STATE));
    dds_waitset_attach(ws.get(), rc.get(), 0);
    dds_publication_matched_status_t st{};
    for (int i = 0; i < 500 && st.current_count == 0 && !stop_; ++i) {
      dds_get_publication_matched_status(w.get(), &st);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (uint64_t step = 1; !stop_; ++step) {
      ssg_core_Clock c{static_cast<int64_t>(step) * step_ns_, step};
      dds_write(w.get(), &c);
      bool got = false;
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (!got && !stop_ && std::chrono::steady_clock::now() < give_up) {
        dds_waitset_wait(ws.get(), nullptr, 0, DDS_MSECS(50));
        void* samples[8] = {nullptr};
        dds_sample_info_t info[8];
        const int n = dds_take(r.get(), samples, info, 8, 8);
        for (int i = 0; i < n; ++i) {
          const auto* ack = static_cast<const ssg_core_ClockAck*>(samples[i]);
          if (info[i].valid_data && process_ == ack->process && ack->step == step) got = true;
        }
        if (n > 0) dds_return_loan(r.get(), samples, n);
      }
      if (!got) {
        if (!stop_)
          ex_->Stop(1, "lock-step clock: no acknowledgement of step " + std::to_string(step));
        return;
      }
      steps_ = static_cast<int64_t>(step);
    }
  }

  Executor* ex_;
  std::string process_;
  int64_t step_ns_;
  std::atomic<bool> stop_{false};
  std::atomic<int64_t> steps_{0};
  std::thread thread_;
};

using control::fake_arm::FlatHandJoints;
using control::fake_arm::Model;

/// The fake arm of ssg::control's tests (fake_arm_plant.h: an ideal position servo, a
/// wrist F/T sensor, a spring table, a movable object) as a component: it publishes
/// `joint_states` and `wrench` every period and records what it commanded and felt.
class FakeArm final : public Component {
 public:
  struct Options : control::fake_arm::FakeArmPlant::Options {
    double rate_hz = 1000.0;
    double wrench_until_s = kInf;  ///< stop publishing the wrench at this time
    enum class Inject { kNone, kNanJoint, kNanWrench, kSixJoints } inject = Inject::kNone;
    double inject_at_s = kInf;  ///< one bad sample at this time
    /// joint_states names joint publish_order[i] i-th (a driver that does not keep the
    /// URDF's order); empty: the URDF's order.
    std::vector<int> publish_order;
  };

  using Record = control::fake_arm::FakeArmPlant::Record;
  struct Command {
    double t_s;  ///< controller's stamp
    arm::JointVector q, qd;
  };

  explicit FakeArm(const Options& o)
      : o_(o),
        plant_(
            o,
            control::ReadSensorToolFile(SSG_CONTROL_TEST_URDF, "iiwa_link_ee", "ft_sensor").tool) {
    for (const auto& j : Model().joints()) names_.push_back(j.name);
    for (int i = 0; i < arm::kNumJoints; ++i)
      order_.push_back(o.publish_order.empty() ? i : o.publish_order[i]);
    for (int i : order_) name_ptrs_.push_back(names_[i].data());
    joints_ = &DeclareOutput<ssg_msgs_JointState>("joint_states", Qos::Sensor());
    wrench_ = &DeclareOutput<ssg_msgs_Wrench>("wrench", Qos::Sensor());
    DeclareInput<ssg_msgs_JointState>(
        "joint_command", Qos::Sensor(), [this](const ssg_msgs_JointState& m, const SampleInfo&) {
          const auto js = msgs::DecodeJointState(m, names_);
          if (!js || js->velocity_radps.size() == 0) return;
          Command c{Seconds(m.header.stamp_ns - start_ns_), arm::JointVector(js->position_rad),
                    arm::JointVector(js->velocity_radps)};
          plant_.SetTarget(c.q);
          commands.push_back(c);
        });
    DeclarePeriodic("step", o.rate_hz, [this] { Step(); });
  }

  void OnActivate() override { start_ns_ = NowNs(); }

  const std::vector<Record>& records() const { return plant_.records; }
  std::vector<Command> commands;
  double first_table_contact_s() const { return plant_.first_table_contact_s; }
  double first_object_contact_s() const { return plant_.first_object_contact_s; }
  int64_t last_wrench_ns = -1;  ///< framework clock of the last wrench published
  int64_t start_ns() const { return start_ns_; }

 private:
  void Step() {
    // Times relative to activation: 0 on the simulation clock, any on the wall clock.
    const double t = Seconds(NowNs() - start_ns_);
    const control::fake_arm::FakeArmPlant::Reading r = plant_.Step(t, 1.0 / o_.rate_hz);
    const bool inject = !injected_ && t >= o_.inject_at_s;
    if (inject) injected_ = true;
    arm::JointVector q_out = r.q;
    if (inject && o_.inject == Options::Inject::kNanJoint) q_out[3] = std::nan("");
    const size_t n = inject && o_.inject == Options::Inject::kSixJoints ? 6 : 7;
    std::vector<double> q(n), qd(n);
    for (size_t i = 0; i < n; ++i) {
      q[i] = q_out[order_[i]];
      qd[i] = r.qd[order_[i]];
    }
    ssg_msgs_JointState js{};
    dds::Borrow(js.header.frame_id, empty_);
    dds::Borrow(js.name, name_ptrs_.data(), n);
    dds::Borrow(js.position_rad, q);
    dds::Borrow(js.velocity_radps, qd);
    joints_->Publish(js);
    if (t < o_.wrench_until_s) {
      const control::Wrench6& w = r.wrench_S;
      ssg_msgs_Wrench m{};
      dds::Borrow(m.header.frame_id, sensor_frame_);
      m.force_n = {w[0], w[1], w[2]};
      m.torque_nm = {w[3], w[4], w[5]};
      if (inject && o_.inject == Options::Inject::kNanWrench) m.force_n.z = std::nan("");
      wrench_->Publish(m);
      last_wrench_ns = NowNs();
    }
  }

  Options o_;
  control::fake_arm::FakeArmPlant plant_;
  std::vector<std::string> names_;
  std::vector<int> order_;
  std::vector<char*> name_ptrs_;
  Output<ssg_msgs_JointState>* joints_;
  Output<ssg_msgs_Wrench>* wrench_;
  bool injected_ = false;
  int64_t start_ns_ = 0;
  std::string empty_, sensor_frame_ = "ft_sensor";
};

/// Publishes what `make` fills in, once, at `at_s` on the framework clock.
template <typename T>
class Sender final : public Component {
 public:
  Sender(double at_s, std::function<void(Output<T>&, int64_t now_ns)> send)
      : at_s_(at_s), send_(std::move(send)) {
    out_ = &DeclareOutput<T>("out", Qos::Reliable(16));
    DeclarePeriodic("send", 1000.0, [this] {
      if (!sent_ && Seconds(NowNs() - start_ns_) >= at_s_) {
        sent_ = true;
        send_(*out_, NowNs());
      }
    });
  }

 private:
  void OnActivate() override { start_ns_ = NowNs(); }

  double at_s_;
  int64_t start_ns_ = 0;
  std::function<void(Output<T>&, int64_t)> send_;
  Output<T>* out_;
  bool sent_ = false;
};

/// Records the controller's status and gripper commands; asks the process to stop
/// `linger_s` after `stop_when` first held.
class StatusSink final : public Component {
 public:
  struct Status {
    double t_s;        ///< stamp, relative to the sink's activation
    int64_t stamp_ns;  ///< stamp on the framework clock
    ssg_msgs_ControllerPhase phase;
    std::string reason, detail, rejection;
    int64_t command_stamp_ns, rejected_stamp_ns;
    double normal_force_n, height_m, alpha_rad, tracking_error_rad;
    bool close_sent;
  };

  explicit StatusSink(std::function<bool(const Status&)> stop_when = nullptr, double linger_s = 0.0)
      : stop_when_(std::move(stop_when)), linger_s_(linger_s) {
    DeclareInput<ssg_msgs_ControllerStatus>(
        "status", Qos::Reliable(32), [this](const ssg_msgs_ControllerStatus& m, const SampleInfo&) {
          statuses.push_back({Seconds(m.header.stamp_ns - start_ns_), m.header.stamp_ns, m.phase,
                              m.reason ? m.reason : "", m.detail ? m.detail : "",
                              m.rejection ? m.rejection : "", m.command_stamp_ns,
                              m.rejected_stamp_ns, m.normal_force_n, m.height_m, m.alpha_rad,
                              m.tracking_error_rad, m.close_sent});
          if (stop_when_ && stop_at_s_ < 0 && stop_when_(statuses.back()))
            stop_at_s_ = statuses.back().t_s + linger_s_;
        });
    DeclareInput<ssg_msgs_GripperCommand>(
        "gripper", Qos::Reliable(10), [this](const ssg_msgs_GripperCommand& m, const SampleInfo&) {
          gripper.push_back({Seconds(m.header.stamp_ns - start_ns_), m.command});
        });
    DeclarePeriodic("stop", 1000.0, [this] {
      if (stop_at_s_ >= 0 && Seconds(NowNs() - start_ns_) >= stop_at_s_)
        RequestShutdown(0, "test condition met");
    });
  }
  void OnActivate() override { start_ns_ = NowNs(); }

  /// The first status in `phase` (nullptr if none).
  const Status* First(ssg_msgs_ControllerPhase phase) const {
    for (const auto& s : statuses)
      if (s.phase == phase) return &s;
    return nullptr;
  }
  /// The first status that carries a rejection (nullptr if none).
  const Status* FirstRejection() const {
    for (const auto& s : statuses)
      if (!s.rejection.empty()) return &s;
    return nullptr;
  }
  /// The distinct phases in the order they were reported.
  std::vector<ssg_msgs_ControllerPhase> Phases() const {
    std::vector<ssg_msgs_ControllerPhase> out;
    for (const auto& s : statuses)
      if (out.empty() || out.back() != s.phase) out.push_back(s.phase);
    return out;
  }

  std::vector<Status> statuses;
  std::vector<std::pair<double, ssg_msgs_GripperCommandType>> gripper;

 private:
  std::function<bool(const Status&)> stop_when_;
  double linger_s_;
  int64_t start_ns_ = 0;
  double stop_at_s_ = -1;
};

}  // namespace ssg::controller::rig
