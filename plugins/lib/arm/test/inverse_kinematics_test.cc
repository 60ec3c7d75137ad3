#include "ssg/arm/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "ssg/arm/arm_error.h"

namespace ssg::arm {
namespace {

// Tests IK round trips: random reachable poses (FK of random joint vectors) are solved
// to 10 µm / 1e-4 rad, with the iterations and residuals reported.
TEST(InverseKinematicsTest, RoundTripsRandomPoses) {
  const RobotModel m = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  const InverseKinematics ik(m, m.X_7_hand());
  std::mt19937 rng(42);
  const JointVector lo = m.lower_limits(), hi = m.upper_limits();
  std::uniform_real_distribution<double> u(0.1, 0.9);
  int solved = 0, iterations = 0;
  double worst = 0;
  const int n = 50;
  for (int k = 0; k < n; ++k) {
    JointVector q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    const Eigen::Isometry3d X = m.CalcHandPose(q);
    const IkResult r = ik.Solve(X, {IkOptions().preferred});
    if (!r.success) continue;
    ++solved;
    iterations += r.iterations;
    const Eigen::Isometry3d Xs = m.CalcHandPose(r.q);
    const double err = (Xs.translation() - X.translation()).norm();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-5);
    EXPECT_LT(OrientationError(X.linear(), Xs.linear()).norm(), 1e-4);
    EXPECT_TRUE(((r.q - lo).array() >= -1e-12).all() && ((hi - r.q).array() >= -1e-12).all());
  }
  std::cout << "IK: " << solved << "/" << n << " solved, mean " << iterations / std::max(1, solved)
            << " iterations, worst residual " << worst << " m\n";
  EXPECT_GE(solved, 48);
}

TEST(InverseKinematicsTest, NullSpaceKeepsPreferredPostureWhenAlreadyThere) {
  const RobotModel m = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  const InverseKinematics ik(m, m.X_7_hand());
  const JointVector home = IkOptions().preferred;
  const IkResult r = ik.Solve(m.CalcHandPose(home), {home});
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.iterations, 1);  // converged before the first step
  EXPECT_LT((r.q - home).norm(), 1e-12);
}

TEST(InverseKinematicsTest, FailsOutOfReachWithResidual) {
  const RobotModel m = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  const InverseKinematics ik(m, m.X_7_hand());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(2.0, 0, 0.3);
  IkOptions o;
  o.random_seeds = 2;
  const IkResult r = ik.Solve(X, {o.preferred}, o);
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.position_error_m, 0.5);
  EXPECT_EQ(r.seeds_tried, 3);
}

TEST(InverseKinematicsTest, AcceptRefusalTriesNextSeed) {
  const RobotModel m = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  const InverseKinematics ik(m, m.X_7_hand());
  IkOptions o;
  int calls = 0;
  o.accept = [&](const JointVector&) { return ++calls > 1; };
  const IkResult r = ik.Solve(m.CalcHandPose(o.preferred), {o.preferred}, o);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.converged_but_refused, 1);
  EXPECT_GE(r.seeds_tried, 2);
}

TEST(InverseKinematicsTest, RefusesNonFiniteTarget) {
  const RobotModel m = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  const InverseKinematics ik(m, m.X_7_hand());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = NAN;
  EXPECT_THROW(ik.Solve(X, {}), ArmError);
}

}  // namespace
}  // namespace ssg::arm
