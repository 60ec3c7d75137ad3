#include "ssg/arm/time_parameterization.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "ssg/arm/arm_error.h"

namespace ssg::arm {
namespace {

const JointVector kVel = (JointVector() << 1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14).finished();
const JointVector kAcc = JointVector::Constant(2.0);

std::vector<JointVector> Path() {
  return {JointVector::Zero(), (JointVector() << 1.0, -0.5, 0.2, -1.5, 0.3, 1.2, 0.7).finished(),
          (JointVector() << 1.02, -0.5, 0.2, -1.5, 0.3, 1.2, 0.7).finished(),
          (JointVector() << -0.5, 0.4, 0.0, -0.8, 0.0, 0.5, 2.0).finished()};
}

TEST(TimeParameterizationTest, RespectsLimitsAndEndsAtWaypoints) {
  const auto path = Path();
  const auto traj = TimeParameterize(path, kVel, kAcc, 0.01);
  ASSERT_GT(traj.size(), 10u);
  EXPECT_EQ(traj.front().q, path.front());
  EXPECT_EQ(traj.back().q, path.back());
  EXPECT_TRUE(traj.back().qd.isZero(1e-12));
  for (size_t k = 0; k < traj.size(); ++k) {
    EXPECT_TRUE((traj[k].qd.cwiseAbs().array() <= kVel.array() * (1 + 1e-9)).all()) << k;
    EXPECT_TRUE((traj[k].qdd.cwiseAbs().array() <= kAcc.array() * (1 + 1e-9)).all()) << k;
    if (k > 0) {
      const double dt = traj[k].time_s - traj[k - 1].time_s;
      EXPECT_GT(dt, 0);
      EXPECT_LE(dt, 0.01 + 1e-12);
      // Positions integrate the velocities: no jumps between samples.
      EXPECT_TRUE(
          ((traj[k].q - traj[k - 1].q).cwiseAbs().array() <= kVel.array() * dt * (1 + 1e-9) + 1e-12)
              .all())
          << k;
    }
  }
}

// Tests that the most constrained joint saturates: a 2 rad move of joint 1 alone takes
// the trapezoid's time 2/v + v/a.
TEST(TimeParameterizationTest, SaturatesTheLimitingJoint) {
  JointVector b = JointVector::Zero();
  b[0] = 2.0;
  const auto traj = TimeParameterize({JointVector::Zero(), b}, kVel, kAcc, 0.01);
  EXPECT_NEAR(traj.back().time_s, 2.0 / kVel[0] + kVel[0] / kAcc[0], 1e-9);
  double vmax = 0;
  for (const auto& p : traj) vmax = std::max(vmax, std::abs(p.qd[0]));
  EXPECT_NEAR(vmax, kVel[0], 1e-9);
}

// Tests the bound on {H}'s speed: a carry-like path from the thesis's home pose is timed
// so that the hand moves at most 0.10 m/s (within 1 %: the gain is sampled, not exact),
// where the joint limits alone let it move several times faster, and the limit binds
// (the peak is within 10 % of it).
TEST(TimeParameterizationTest, HandSpeedLimitBoundsTheHandsSpeed) {
  const RobotModel model = RobotModel::LoadDefault();
  const JointVector home = (JointVector() << 0, 0.3, 0, -1.5, 0, 1.2, 0.7).finished();
  const std::vector<JointVector> path = {
      home, (JointVector() << 0.9, 0.6, 0.1, -1.0, 0.2, 1.4, 0.7).finished(),
      (JointVector() << 0.9, 0.2, 0.1, -1.6, 0.2, 1.1, 0.4).finished()};
  const auto free = TimeParameterize(path, kVel * 0.5, kAcc, 0.01);
  const double free_peak = PeakHandSpeed(model, free);
  ASSERT_GT(free_peak, 0.3) << "the test needs a path the joint limits let run fast";
  const auto slow = TimeParameterize(path, kVel * 0.5, kAcc, 0.01, {&model, 0.10});
  const double peak = PeakHandSpeed(model, slow);
  std::printf("hand peak %.3f m/s with the joint limits alone, %.4f m/s with the bound\n",
              free_peak, peak);
  EXPECT_LE(peak, 0.10 * 1.01);
  EXPECT_GE(peak, 0.10 * 0.9);
  EXPECT_EQ(slow.back().q, path.back());
  EXPECT_GT(slow.back().time_s, free.back().time_s * 2);
  EXPECT_THROW(TimeParameterize(path, kVel, kAcc, 0.01, {&model, 0.0}), ArmError);
}

TEST(TimeParameterizationTest, RefusesBadLimits) {
  EXPECT_THROW(TimeParameterize(Path(), -kVel, kAcc, 0.01), ArmError);
  EXPECT_THROW(TimeParameterize(Path(), kVel, kAcc, 0.0), ArmError);
  auto p = Path();
  p[1][0] = NAN;
  EXPECT_THROW(TimeParameterize(p, kVel, kAcc, 0.01), ArmError);
}

}  // namespace
}  // namespace ssg::arm
