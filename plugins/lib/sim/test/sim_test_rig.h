#pragma once

// Test rig: drives the simulated arm like a Cartesian controller would (differential
// inverse kinematics from ssg::arm, one joint command per millisecond), so that the
// physical-sanity tests move the hand the way the pipeline will.

#include <Eigen/Dense>
#include <deque>
#include <stdexcept>
#include <string>

#include "ssg/arm/inverse_kinematics.h"
#include "ssg/arm/robot_model.h"
#include "ssg/sim/world.h"

namespace ssg::sim::testing {

/// {H} in the grasp orientation of the pipeline: y (the approach) along `approach` in
/// the table plane, z up (fingers up, scoop flat), then pitched nose-down by `pitch_rad`
/// about {H} x, which keeps the arm's wrist (link 6, 60 mm radius about the flange axis,
/// 52.5 mm above the scoop) off the table while the scoop lies on it.
inline Eigen::Isometry3d GraspPose(const Eigen::Vector3d& p, const Eigen::Vector3d& approach,
                                   double pitch_rad = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d y = Eigen::Vector3d(approach.x(), approach.y(), 0).normalized();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.linear() = X.linear() * Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitX()).matrix();
  X.translation() = p;
  return X;
}

/// Joints holding {H} at X_base_hand (IK from q_home); throws when there is none.
inline arm::JointVector SolveHand(const arm::RobotModel& robot, const Eigen::Isometry3d& X) {
  const arm::InverseKinematics ik(robot, robot.X_7_hand());
  const arm::JointVector q_home = (arm::JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();
  const arm::IkResult r = ik.Solve(X, {q_home});
  if (!r.success) throw std::runtime_error("test rig: no IK solution for the hand pose");
  return r.q;
}

class ArmRig {
 public:
  explicit ArmRig(World* world)
      : world_(world), robot_(arm::RobotModel::LoadDefault()), q_cmd_(world->q()) {
    X_cmd_ = robot_.CalcHandPose(q_cmd_);
  }

  World& world() { return *world_; }
  const arm::RobotModel& robot() const { return robot_; }
  const Eigen::Isometry3d& X_cmd() const { return X_cmd_; }
  const arm::JointVector& q_cmd() const { return q_cmd_; }

  /// Moves the commanded {H} at v_mps for duration_s (one command a millisecond), the
  /// speed ramped up and down over ramp_s at both ends (the facts note: steps of speed
  /// read as false contact forces), calling `each_ms` after every millisecond.
  /// With force_n > 0, the hand's z follows the force loop of Press meanwhile (the
  /// hybrid force-velocity control of section 3.3.3, in its simplest form).
  template <typename F>
  void MoveHand(const Eigen::Vector3d& v_mps, double duration_s, double ramp_s, F each_ms,
                double force_n = 0.0) {
    const double dt = 0.001;
    const int n = static_cast<int>(std::lround(duration_s / dt));
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) * dt;
      const double s =
          ramp_s > 0 ? std::clamp(std::min(t, duration_s - t) / ramp_s, 0.0, 1.0) : 1.0;
      X_cmd_.translation() += s * v_mps * dt;
      if (force_n > 0) X_cmd_.translation().z() += ForceLoopSpeed(force_n) * dt;
      Track(dt);
      each_ms();
    }
  }
  void MoveHand(const Eigen::Vector3d& v_mps, double duration_s, double ramp_s = 0.0) {
    MoveHand(v_mps, duration_s, ramp_s, [] {});
  }
  void Hold(double duration_s) { MoveHand(Eigen::Vector3d::Zero(), duration_s); }

  /// [N] contact force on the tool along base z, from the wrist sensor minus its tare,
  /// averaged over the last 10 ms (the facts note: 0.11 N chatter raw, 0.009 N after).
  double NormalForce() const {
    double s = 0;
    for (double f : force_window_) s += f;
    return force_window_.empty() ? 0.0 : s / force_window_.size();
  }
  /// Tares the sensor: the tool's weight at rest, in {base}.
  void Tare() { tare_B_ = world_->X_base_sensor().linear() * world_->RawWrench().head<3>(); }

  /// Lowers the hand until the table pushes the tool up with force_n (an integral force
  /// loop on the wrist sensor, 1 cm/s at most), for duration_s. Returns the mean force
  /// over its last 0.2 s.
  double Press(double force_n, double duration_s) {
    const double dt = 0.001;
    double sum = 0;
    int n = 0;
    for (double t = 0; t < duration_s; t += dt) {
      X_cmd_.translation().z() += ForceLoopSpeed(force_n) * dt;
      Track(dt);
      if (t > duration_s - 0.2) {
        sum += NormalForce();
        ++n;
      }
    }
    return n ? sum / n : 0.0;
  }

  /// [m/s] along base z: 1 cm/s per newton of force error, at most 1 cm/s.
  double ForceLoopSpeed(double force_n) const {
    return std::clamp(-0.01 * (force_n - NormalForce()), -0.01, 0.01);
  }

  /// One millisecond: a joint command towards the commanded pose (one Newton step of
  /// differential IK from the last command), then one millisecond of physics.
  void Track(double dt) {
    const Eigen::Isometry3d X = robot_.CalcHandPose(q_cmd_);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = arm::OrientationError(X_cmd_.linear(), X.linear());
    e.tail<3>() = X_cmd_.translation() - X.translation();
    const arm::Jacobian J = robot_.CalcJacobian(q_cmd_, robot_.X_7_hand());
    const Eigen::Matrix<double, 6, 6> JJt =
        J * J.transpose() + 1e-8 * Eigen::Matrix<double, 6, 6>::Identity();
    const arm::JointVector dq = J.transpose() * JJt.ldlt().solve(e);
    q_cmd_ += dq;
    world_->CommandJoints(q_cmd_, dq / dt);
    world_->Step(static_cast<int>(std::lround(dt / world_->spec().physics.timestep_s)));
    const Eigen::Vector3d f_B = world_->X_base_sensor().linear() * world_->RawWrench().head<3>();
    force_window_.push_back(f_B.z() - tare_B_.z());
    if (force_window_.size() > 10) force_window_.pop_front();
  }

 private:
  World* world_;
  arm::RobotModel robot_;
  arm::JointVector q_cmd_;
  Eigen::Isometry3d X_cmd_;
  Eigen::Vector3d tare_B_ = Eigen::Vector3d::Zero();
  std::deque<double> force_window_;
};

}  // namespace ssg::sim::testing
