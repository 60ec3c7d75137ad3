#pragma once

// A fake iiwa for the controller's tests, in plain C++ (no DDS): a position-controlled
// arm (the commanded position is reached in one period) with a wrist F/T sensor, a
// spring table under the scoop and, optionally, an object ahead of it that slides once
// pushed harder than its friction. The phase machine's tests (arm_controller_test.cc)
// step it directly; the plugin's tests wrap it in a DDS component
// (plugins/controller/hybrid_force_velocity/test/controller_test_support.h).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "ssg/arm/gripper_geometry.h"
#include "ssg/arm/inverse_kinematics.h"
#include "ssg/arm/robot_model.h"
#include "ssg/control/types.h"
#include "ssg/control/wrench_compensation.h"

namespace ssg::control::fake_arm {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The shipped arm model (the plugin loads the same file through DefaultUrdfPath()).
inline const arm::RobotModel& Model() {
  static const arm::RobotModel* m =
      new arm::RobotModel(arm::RobotModel::FromUrdfFile(SSG_CONTROL_TEST_URDF));
  return *m;
}

/// The scoop plate's underside corners in {H}, as the controller computes them.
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

/// The arm, the table and the object; Step() advances one period and returns what the
/// arm's drivers would publish.
class FakeArmPlant {
 public:
  struct Options {
    arm::JointVector q0 = arm::JointVector::Zero();
    double table_height_m = -0.02;
    double table_stiffness_npm = 5000.0;  ///< [N/m]
    double friction = 0.4;                ///< Coulomb, regularised below 1 mm/s
    double object_x_m = kInf;             ///< the object's near face (x of the base frame)
    double object_stiffness_npm = 2000.0;
    double object_friction_n = 1.0;  ///< [N] push at which the object starts to slide
    Wrench6 sensor_bias = Wrench6::Zero();
    double noise_n = 0.0;  ///< [N] white noise on the force (torque: x 0.01 m)
  };

  struct Record {
    double t_s;
    arm::JointVector q;
    Eigen::Vector3d p_hand;   ///< {H} origin in the base frame
    Eigen::Vector3d f_table;  ///< true force of the table on the scoop, base frame
    double f_object_n;        ///< true push of the object against the scoop
  };

  /// What the sensors read after a step.
  struct Reading {
    arm::JointVector q, qd;
    Wrench6 wrench_S;  ///< what the tool exerts on the sensor, in S (the flange frame)
  };

  /// `tool`: what hangs below the sensor (the URDF's, ReadSensorTool).
  FakeArmPlant(const Options& o, const ToolInertia& tool)
      : o_(o), tool_(tool), corners_(ScoopCorners()), object_x_(o.object_x_m), rng_(7) {
    q_ = q_prev_ = q_target_ = o.q0;
  }

  /// The position the servo reaches at the next step.
  void SetTarget(const arm::JointVector& q) { q_target_ = q; }

  /// Moves to the target over `dt_s` and reads the sensors at time `t_s`.
  Reading Step(double t_s, double dt_s) {
    q_prev_ = q_;
    q_ = q_target_;
    const arm::JointVector qd = (q_ - q_prev_) / dt_s;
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
          have_prev_ ? Eigen::Vector3d((p - prev_corner_[i]) / dt_s) : Eigen::Vector3d::Zero();
      prev_corner_[i] = p;
      const double pen = o_.table_height_m - p.z();
      if (pen > 0) {
        const double fn = o_.table_stiffness_npm * pen;
        const Eigen::Vector3d vt(v.x(), v.y(), 0);
        const Eigen::Vector3d fi =
            Eigen::Vector3d(0, 0, fn) - o_.friction * fn * vt / std::max(vt.norm(), 1e-3);
        f_table += fi;
        tau += (p - p_S).cross(fi);
        if (first_table_contact_s < 0) first_table_contact_s = t_s;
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
      if (first_object_contact_s < 0) first_object_contact_s = t_s;
    }
    const Eigen::Vector3d f = f_table + Eigen::Vector3d(-f_object, 0, 0);
    // The reading: what the tool exerts on the sensor (quasi-static: weight + contacts).
    const Eigen::Vector3d g(0, 0, -9.81);
    const Eigen::Matrix3d R = X_B_S.linear();
    const Eigen::Vector3d p_com = X_B_S * tool_.p_S_com_m;
    const Eigen::Vector3d weight = tool_.mass_kg * g;
    const Eigen::Vector3d f_S = R.transpose() * (weight + f);
    const Eigen::Vector3d tau_S =
        R.transpose() * ((p_com - X_B_S.translation()).cross(weight) + tau);
    Reading r{q_, qd, Wrench6::Zero()};
    r.wrench_S << f_S, tau_S;
    r.wrench_S += o_.sensor_bias;
    if (o_.noise_n > 0) {
      std::normal_distribution<double> n(0.0, o_.noise_n);
      for (int i = 0; i < 3; ++i) r.wrench_S[i] += n(rng_);
      for (int i = 3; i < 6; ++i) r.wrench_S[i] += 0.01 * n(rng_);
    }
    records.push_back({t_s, q_, X_B_H.translation(), f_table, f_object});
    return r;
  }

  std::vector<Record> records;
  double first_table_contact_s = -1, first_object_contact_s = -1;

 private:
  Options o_;
  ToolInertia tool_;
  std::vector<Eigen::Vector3d> corners_;
  Eigen::Vector3d prev_corner_[4];
  bool have_prev_ = false;
  double object_x_;
  std::mt19937 rng_;
  arm::JointVector q_, q_prev_, q_target_;
};

}  // namespace ssg::control::fake_arm
