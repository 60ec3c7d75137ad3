#include "ssg/control/trajectory_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace ssg::control {
namespace {

using arm::JointVector;

TrajectoryFollower::Limits TestLimits() {
  TrajectoryFollower::Limits l;
  l.lower_rad = JointVector::Constant(-2.0);
  l.upper_rad = JointVector::Constant(2.0);
  l.velocity_radps = JointVector::Constant(1.0);
  l.start_tolerance_rad = 0.05;
  l.blend_s = 0.2;
  return l;
}

TrajectoryFollower::Point P(double t, double q, double qd = 0.0) {
  TrajectoryFollower::Point p;
  p.time_s = t;
  p.q_rad = JointVector::Constant(q);
  p.qd_radps = JointVector::Constant(qd);
  return p;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Tests that a cubic q(t) = t^3 / 4 sampled with its exact velocities is reproduced exactly
// by the Hermite interpolation between the samples (cubic Hermite is exact on cubics).
TEST(TrajectoryFollowerTest, HermiteIsExactOnACubic) {
  std::vector<TrajectoryFollower::Point> pts;
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.25 * k;
    pts.push_back(P(t, 0.25 * t * t * t, 0.75 * t * t));
  }
  const TrajectoryFollower f(pts, true, JointVector::Zero(), TestLimits());
  for (double t = 0.3; t < 1.0; t += 0.037) {  // past the 0.2 s blend (no offset anyway)
    const auto s = f.At(t);
    EXPECT_NEAR(s.q_rad[3], 0.25 * t * t * t, 1e-12) << t;
    EXPECT_NEAR(s.qd_radps[3], 0.75 * t * t, 1e-12) << t;
    EXPECT_FALSE(s.done);
  }
  const auto end = f.At(1.5);
  EXPECT_TRUE(end.done);
  EXPECT_DOUBLE_EQ(end.q_rad[0], 0.25);
  EXPECT_DOUBLE_EQ(end.qd_radps[0], 0.0);
}

TEST(TrajectoryFollowerTest, LinearWithoutVelocities) {
  const TrajectoryFollower f({P(0, 0), P(1, 0.5)}, false, JointVector::Zero(), TestLimits());
  EXPECT_NEAR(f.At(0.4).q_rad[2], 0.2, 1e-12);
  EXPECT_NEAR(f.At(0.4).qd_radps[2], 0.5, 1e-12);
}

// Tests that a start 0.03 rad off the first point is blended out: the sample starts at
// the commanded position, is on the trajectory after blend_s, and the blend's velocity
// integrates to the offset.
TEST(TrajectoryFollowerTest, StartOffsetIsBlendedOut) {
  const JointVector start = JointVector::Constant(0.03);
  const TrajectoryFollower f({P(0, 0), P(1, 0)}, true, start, TestLimits());
  EXPECT_NEAR(f.At(0).q_rad[0], 0.03, 1e-12);
  EXPECT_NEAR(f.At(0.1).q_rad[0], 0.015, 1e-12);
  EXPECT_NEAR(f.At(0.2).q_rad[0], 0.0, 1e-12);
  double integral = 0.03;
  for (double t = 0; t < 0.2; t += 1e-4) integral += f.At(t + 5e-5).qd_radps[0] * 1e-4;
  EXPECT_NEAR(integral, 0.0, 1e-6);
}

TEST(TrajectoryFollowerTest, LaterFirstPointStartsFromTheCommandedPosition) {
  const JointVector start = JointVector::Constant(0.3);
  const TrajectoryFollower f({P(1.0, 0.0)}, false, start, TestLimits());
  EXPECT_EQ(f.size(), 2u);
  EXPECT_NEAR(f.At(0.0).q_rad[0], 0.3, 1e-12);
  EXPECT_NEAR(f.At(0.5).q_rad[0], 0.15, 1e-12);
  EXPECT_TRUE(f.At(1.0).done);
}

TEST(TrajectoryFollowerTest, RefusesWhatItCannotFollow) {
  const auto lim = TestLimits();
  const JointVector z = JointVector::Zero();
  EXPECT_NE(Message([&] { TrajectoryFollower({}, false, z, lim); }).find("no points"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0), P(0, 0.1)}, false, z, lim);
            }).find("point 1: time_from_start"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0), P(1, NAN)}, false, z, lim);
            }).find("point 1: position of joint 1 is nan"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0), P(5, 2.5)}, false, z, lim);
            }).find("outside its limits"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0), P(0.1, 0.5)}, false, z, lim);
            }).find("would move at 5.0000 rad/s"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0, 2.0), P(1, 0.5)}, true, z, lim);
            }).find("velocity 2.0000 rad/s is above its limit"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              TrajectoryFollower({P(0, 0.2), P(1, 0.5)}, false, z, lim);
            }).find("0.2000 rad from the commanded position"),
            std::string::npos);
}

}  // namespace
}  // namespace ssg::control
