#pragma once

// What the controller plugin's tests drive it with: a lock-step simulation clock, a
// fake arm with a spring table and a movable object, senders and sinks. Everything
// runs in one ssg::Executor on the test's private DDS domain (TestDomain()), through
// the framework's loopback-only configuration.

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sensor_tool.h"
#include "ssg/arm/gripper_geometry.h"
#include "ssg/arm/inverse_kinematics.h"
#include "ssg/arm/robot_model.h"
#include "ssg/framework/executor.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::controller::rig {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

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

/// The shipped arm model (the plugin loads the same file through DefaultUrdfPath()).
inline const arm::RobotModel& Model() {
  static const arm::RobotModel* m =
      new arm::RobotModel(arm::RobotModel::FromUrdfFile(SSG_CONTROLLER_TEST_URDF));
  return *m;
}

/// The scoop plate's underside corners in {H}, as the plugin computes them.
inline std::vector<Eigen::Vector3d> ScoopCorners() {
  std::vector<Eigen::Vector3d> out;
  for (const arm::Shape& s : arm::GripperShapes()) {
    if (s.name != "gripper_scoop") continue;
    const Eigen::Vector3d h = s.size_m / 2;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        out.push_back(s.X_body_shape * Eigen::Vector3d(sx * h.x(), sy * h.y(), -h.z()));
  }
  return out;
}

/// Joint positions with the hand flat ({H} z up), sliding direction {H} y = +x of the
/// base, its origin (the scoop hinge) at `p_base_hand`.
inline arm::JointVector FlatHandJoints(const Eigen::Vector3d& p_base_hand) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  X.linear().col(1) = Eigen::Vector3d(1, 0, 0);
  X.linear().col(2) = Eigen::Vector3d(0, 0, 1);
  X.translation() = p_base_hand;
  const arm::InverseKinematics ik(Model(), Model().X_7_hand());
  const arm::IkResult r =
      ik.Solve(X, {(arm::JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished()});
  EXPECT_TRUE(r.success) << "no IK for the test's start pose";
  return r.q;
}

/// A position-controlled arm (the command's position is reached in one period) with a
/// wrist F/T sensor, a spring table under the scoop and, optionally, an object ahead of
/// it that slides once pushed harder than its friction. It publishes `joint_states`
/// and `wrench` every period and records what it commanded and felt.
class FakeArm final : public Component {
 public:
  struct Options {
    arm::JointVector q0 = arm::JointVector::Zero();
    double rate_hz = 1000.0;
    double table_height_m = -0.02;
    double table_stiffness_npm = 5000.0;  ///< [N/m]
    double friction = 0.4;                ///< Coulomb, regularised below 1 mm/s
    double object_x_m = kInf;             ///< the object's near face (x of the base frame)
    double object_stiffness_npm = 2000.0;
    double object_friction_n = 1.0;  ///< [N] push at which the object starts to slide
    Eigen::Matrix<double, 6, 1> sensor_bias = Eigen::Matrix<double, 6, 1>::Zero();
    double noise_n = 0.0;          ///< [N] white noise on the force (torque: x 0.01 m)
    double wrench_until_s = kInf;  ///< stop publishing the wrench at this time
    enum class Inject { kNone, kNanJoint, kNanWrench, kSixJoints } inject = Inject::kNone;
    double inject_at_s = kInf;  ///< one bad sample at this time
  };

  struct Record {
    double t_s;
    arm::JointVector q;
    Eigen::Vector3d p_hand;   ///< {H} origin in the base frame
    Eigen::Vector3d f_table;  ///< true force of the table on the scoop, base frame
    double f_object_n;        ///< true push of the object against the scoop
  };
  struct Command {
    double t_s;  ///< controller's stamp
    arm::JointVector q, qd;
  };

  explicit FakeArm(const Options& o)
      : o_(o),
        tool_(ReadSensorToolFile(SSG_CONTROLLER_TEST_URDF, "iiwa_link_ee", "ft_sensor")),
        corners_(ScoopCorners()),
        rng_(7) {
    q_ = q_prev_ = q_target_ = o.q0;
    for (const auto& j : Model().joints()) names_.push_back(j.name);
    for (auto& n : names_) name_ptrs_.push_back(n.data());
    joints_ = &DeclareOutput<ssg_msgs_JointState>("joint_states", Qos::Sensor());
    wrench_ = &DeclareOutput<ssg_msgs_Wrench>("wrench", Qos::Sensor());
    DeclareInput<ssg_msgs_JointState>(
        "joint_command", Qos::Sensor(), [this](const ssg_msgs_JointState& m, const SampleInfo&) {
          Command c{Seconds(m.header.stamp_ns - start_ns_), {}, {}};
          if (m.position_rad._length != 7 || m.velocity_radps._length != 7) return;
          for (int i = 0; i < 7; ++i) {
            c.q[i] = m.position_rad._buffer[i];
            c.qd[i] = m.velocity_radps._buffer[i];
          }
          q_target_ = c.q;
          commands.push_back(c);
        });
    DeclarePeriodic("step", o.rate_hz, [this] { Step(); });
  }

  void OnActivate() override { start_ns_ = NowNs(); }

  std::vector<Record> records;
  std::vector<Command> commands;
  double first_table_contact_s = -1, first_object_contact_s = -1;
  int64_t last_wrench_ns = -1;  ///< framework clock of the last wrench published
  int64_t start_ns() const { return start_ns_; }

 private:
  void Step() {
    // Times relative to activation: 0 on the simulation clock, any on the wall clock.
    const double t = Seconds(NowNs() - start_ns_);
    const double dt = 1.0 / o_.rate_hz;
    q_prev_ = q_;
    q_ = q_target_;
    const arm::JointVector qd = (q_ - q_prev_) / dt;
    arm::BodyPoses X;
    Model().CalcBodyPoses(q_, &X);
    const Eigen::Isometry3d X_B_S = X[7] * Model().X_7_flange();
    const Eigen::Isometry3d X_B_H = X[7] * Model().X_7_hand();
    // Contact forces on the tool and their torque about the sensor origin, base frame.
    Eigen::Vector3d f_table = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();
    const Eigen::Vector3d p_S = X_B_S.translation();
    int front = -1;
    for (size_t i = 0; i < corners_.size(); ++i) {
      const Eigen::Vector3d p = X_B_H * corners_[i];
      const Eigen::Vector3d v =
          have_prev_ ? Eigen::Vector3d((p - prev_corner_[i]) / dt) : Eigen::Vector3d::Zero();
      prev_corner_[i] = p;
      const double pen = o_.table_height_m - p.z();
      if (pen > 0) {
        const double fn = o_.table_stiffness_npm * pen;
        const Eigen::Vector3d vt(v.x(), v.y(), 0);
        const Eigen::Vector3d fi =
            Eigen::Vector3d(0, 0, fn) - o_.friction * fn * vt / std::max(vt.norm(), 1e-3);
        f_table += fi;
        tau += (p - p_S).cross(fi);
        if (first_table_contact_s < 0) first_table_contact_s = t;
      }
      if (front < 0 || p.x() > prev_corner_[front].x()) front = static_cast<int>(i);
    }
    have_prev_ = true;
    // The object: a spring on the scoop's front edge that slides away (its face follows
    // the scoop) once pushed harder than its friction, so the push saturates there.
    double f_object = 0;
    const Eigen::Vector3d& p_front = prev_corner_[front];
    const double push = p_front.x() - object_x_;
    if (push > 0 && p_front.z() < o_.table_height_m + 0.05) {
      f_object = std::min(o_.object_stiffness_npm * push, o_.object_friction_n);
      object_x_ = std::max(object_x_, p_front.x() - o_.object_friction_n / o_.object_stiffness_npm);
      tau += (p_front - p_S).cross(Eigen::Vector3d(-f_object, 0, 0));
      if (first_object_contact_s < 0) first_object_contact_s = t;
    }
    const Eigen::Vector3d f = f_table + Eigen::Vector3d(-f_object, 0, 0);
    // The reading: what the tool exerts on the sensor (quasi-static: weight + contacts).
    const Eigen::Vector3d g(0, 0, -9.81);
    const Eigen::Matrix3d R = X_B_S.linear();
    const Eigen::Vector3d p_com = X_B_S * tool_.tool.p_S_com_m;
    const Eigen::Vector3d weight = tool_.tool.mass_kg * g;
    const Eigen::Vector3d f_S = R.transpose() * (weight + f);
    const Eigen::Vector3d tau_S =
        R.transpose() * ((p_com - X_B_S.translation()).cross(weight) + tau);
    Eigen::Matrix<double, 6, 1> w;
    w << f_S, tau_S;
    w += o_.sensor_bias;
    if (o_.noise_n > 0) {
      std::normal_distribution<double> n(0.0, o_.noise_n);
      for (int i = 0; i < 3; ++i) w[i] += n(rng_);
      for (int i = 3; i < 6; ++i) w[i] += 0.01 * n(rng_);
    }
    records.push_back({t, q_, X_B_H.translation(), f_table, f_object});

    const bool inject = !injected_ && t >= o_.inject_at_s;
    if (inject) injected_ = true;
    ssg_msgs_JointState js{};
    dds::Borrow(js.header.frame_id, empty_);
    arm::JointVector q_out = q_;
    if (inject && o_.inject == Options::Inject::kNanJoint) q_out[3] = std::nan("");
    const size_t n = inject && o_.inject == Options::Inject::kSixJoints ? 6 : 7;
    dds::Borrow(js.name, name_ptrs_.data(), n);
    dds::Borrow(js.position_rad, q_out.data(), n);
    arm::JointVector qd_out = qd;
    dds::Borrow(js.velocity_radps, qd_out.data(), n);
    joints_->Publish(js);
    if (t < o_.wrench_until_s) {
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
  SensorTool tool_;
  std::vector<Eigen::Vector3d> corners_;
  Eigen::Vector3d prev_corner_[4];
  bool have_prev_ = false;
  double object_x_ = o_.object_x_m;
  std::mt19937 rng_;
  arm::JointVector q_, q_prev_, q_target_;
  std::vector<std::string> names_;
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
