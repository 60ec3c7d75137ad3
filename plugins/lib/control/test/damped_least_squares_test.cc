#include "ssg/control/damped_least_squares.h"

#include <gtest/gtest.h>

#include <random>

namespace ssg::control {
namespace {

DampedLeastSquares::Limits Limits(int n, double qmax, double vmax) {
  DampedLeastSquares::Limits l;
  l.q_min_rad = Eigen::VectorXd::Constant(n, -qmax);
  l.q_max_rad = Eigen::VectorXd::Constant(n, qmax);
  l.qdot_max_radps = Eigen::VectorXd::Constant(n, vmax);
  return l;
}

Eigen::MatrixXd RandomJacobian(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd J(6, n);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < n; ++j) J(i, j) = u(rng);
  return J;
}

// Tests that away from limits and singularities the twist is tracked exactly.
TEST(DampedLeastSquaresTest, TracksTheTwistWhenWellConditioned) {
  const DampedLeastSquares dls({}, Limits(7, 3.0, 10.0));
  const Eigen::MatrixXd J = RandomJacobian(7, 1);
  Twist6 xi;
  xi << 0.02, -0.01, 0.0, 0.1, 0.0, -0.05;
  const auto r = dls.Solve(J, xi, Eigen::VectorXd::Zero(7), 0.001);
  EXPECT_LT((r.achieved_twist - xi).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(r.scale, 1.0);
}

// Tests the velocity limits: the result is scaled down uniformly, the twist keeps its
// direction.
TEST(DampedLeastSquaresTest, ScalesToTheVelocityLimitKeepingTheDirection) {
  const DampedLeastSquares dls({}, Limits(7, 3.0, 0.2));
  const Eigen::MatrixXd J = RandomJacobian(7, 2);
  Twist6 xi;
  xi << 1.0, 0.5, -0.3, 0.0, 0.2, 0.0;
  const auto r = dls.Solve(J, xi, Eigen::VectorXd::Zero(7), 0.001);
  EXPECT_LT(r.scale, 1.0);
  EXPECT_LE(r.qdot_radps.cwiseAbs().maxCoeff(), 0.2 + 1e-12);
  EXPECT_NEAR(r.qdot_radps.cwiseAbs().maxCoeff(), 0.2, 1e-12);
  EXPECT_LT((r.achieved_twist - r.scale * xi).norm(), 1e-9);
}

// Tests the position limits: a joint at its limit is not driven past it; the others
// take over the task (7 joints for 6 DOF: one can be spared).
TEST(DampedLeastSquaresTest, NeverDrivesAJointPastItsLimit) {
  const DampedLeastSquares dls({}, Limits(7, 1.0, 10.0));
  const Eigen::MatrixXd J = RandomJacobian(7, 3);
  Twist6 xi;
  xi << 0.05, 0.02, -0.03, 0.1, 0.0, 0.0;
  const auto free = dls.Solve(J, xi, Eigen::VectorXd::Zero(7), 0.001);
  // Put the joint that moves fastest right at the limit it moves towards.
  Eigen::Index j;
  free.qdot_radps.cwiseAbs().maxCoeff(&j);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[j] = free.qdot_radps[j] > 0 ? 0.99 : -0.99;
  const auto r = dls.Solve(J, xi, q, 0.001);
  EXPECT_TRUE(r.frozen[j]);
  EXPECT_DOUBLE_EQ(r.qdot_radps[j], 0.0);
  for (int i = 0; i < 7; ++i) {
    if (i == j) continue;  // started inside the margin; held still (checked above)
    const double next = q[i] + r.qdot_radps[i] * 0.001;
    EXPECT_LE(std::abs(next), 1.0 - 0.02 + 1e-12) << i;
  }
  EXPECT_LT((r.achieved_twist - xi).norm(), 1e-6);  // the six others still do the task
}

// Tests the damping: at a singular Jacobian the velocities stay bounded.
TEST(DampedLeastSquaresTest, StaysBoundedAtASingularity) {
  const DampedLeastSquares dls({}, Limits(6, 3.0, 1e6));
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(6, 6);
  J(5, 5) = 1e-9;  // the last direction is lost
  Twist6 xi = Twist6::Zero();
  xi[5] = 0.1;
  const auto r = dls.Solve(J, xi, Eigen::VectorXd::Zero(6), 0.001);
  // Undamped: 1e8 rad/s. Damped: sigma / (sigma^2 + lambda^2) * 0.1 ~ 0.
  EXPECT_LT(r.qdot_radps.norm(), 1e-3);
}

TEST(DampedLeastSquaresTest, RejectsMismatchedSizes) {
  const DampedLeastSquares dls({}, Limits(7, 1.0, 1.0));
  EXPECT_THROW(
      dls.Solve(Eigen::MatrixXd::Zero(6, 6), Twist6::Zero(), Eigen::VectorXd::Zero(7), 0.001),
      std::invalid_argument);
  auto bad = Limits(7, 1.0, 1.0);
  bad.qdot_max_radps[2] = 0.0;
  EXPECT_THROW(DampedLeastSquares({}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace ssg::control
