#include "ssg/control/safety_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ssg::control {
namespace {

SafetyMonitor::Params Params() {
  SafetyMonitor::Params p;
  p.force_limit_n = 15.0;
  p.wrench_timeout_s = 0.05;
  p.joint_state_timeout_s = 0.1;
  p.q_min_rad = Eigen::VectorXd::Constant(2, -1.0);
  p.q_max_rad = Eigen::VectorXd::Constant(2, 1.0);
  return p;
}

const Eigen::Vector3d kOneNewton(0, 0, 1.0);

// Tests the watchdog: samples every 10 ms keep it quiet; once the wrench stops it trips
// after the 50 ms timeout, not before.
TEST(SafetyMonitorTest, WatchdogTripsAfterTheTimeoutAndNotBefore) {
  SafetyMonitor m(Params());
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  for (int k = 0; k < 1000; ++k) {  // 1 s at 1 kHz
    if (k % 10 == 0) m.OnWrench();
    if (k % 10 == 0) m.OnJointState();
    ASSERT_EQ(m.Step(0.001, kOneNewton, q), AbortReason::kNone) << k;
  }
  // Wrench stops; joint states go on.
  int steps = 0;
  while (m.Step(0.001, kOneNewton, q) == AbortReason::kNone) {
    if (steps % 10 == 0) m.OnJointState();
    ++steps;
    ASSERT_LT(steps, 1000);
  }
  EXPECT_EQ(m.reason(), AbortReason::kWrenchTimeout);
  // Last wrench at k = 990: age at trip > 50 ms, and it did not trip at 50 ms or earlier.
  EXPECT_GT(m.wrench_age_s(), 0.05);
  EXPECT_LT(m.wrench_age_s(), 0.0525);
}

TEST(SafetyMonitorTest, JointStateWatchdogAndAStreamThatNeverStarts) {
  SafetyMonitor m(Params());
  int steps = 0;
  while (m.Step(0.001, kOneNewton, Eigen::VectorXd::Zero(2)) == AbortReason::kNone) {
    m.OnWrench();
    ++steps;
  }
  EXPECT_EQ(m.reason(), AbortReason::kJointStateTimeout);
  EXPECT_NEAR(steps, 100, 1);
}

TEST(SafetyMonitorTest, ForceLimitAndNaNTrip) {
  SafetyMonitor m(Params());
  m.OnWrench();
  m.OnJointState();
  EXPECT_EQ(m.Step(0.001, Eigen::Vector3d(0, 0, 14.9), Eigen::VectorXd::Zero(2)),
            AbortReason::kNone);
  EXPECT_EQ(m.Step(0.001, Eigen::Vector3d(10, 0, 12), Eigen::VectorXd::Zero(2)),
            AbortReason::kForceLimit);
  SafetyMonitor n(Params());
  EXPECT_EQ(n.Step(0.001, Eigen::Vector3d(0, std::nan(""), 0), Eigen::VectorXd::Zero(2)),
            AbortReason::kForceLimit);
}

TEST(SafetyMonitorTest, JointLimitBreachNamesTheJointAndLatches) {
  SafetyMonitor m(Params());
  m.OnWrench();
  m.OnJointState();
  EXPECT_EQ(m.Step(0.001, kOneNewton, Eigen::Vector2d(0.0, 1.01)), AbortReason::kJointLimit);
  EXPECT_EQ(m.breached_joint(), 1);
  m.OnWrench();
  m.OnJointState();
  // Back inside the limits with fresh samples: still aborted until Reset().
  EXPECT_EQ(m.Step(0.001, kOneNewton, Eigen::Vector2d(0.0, 0.0)), AbortReason::kJointLimit);
  m.Reset();
  m.OnWrench();
  m.OnJointState();
  EXPECT_EQ(m.Step(0.001, kOneNewton, Eigen::Vector2d(0.0, 0.0)), AbortReason::kNone);
  EXPECT_STREQ(ToString(AbortReason::kWrenchTimeout), "wrench_timeout");
}

}  // namespace
}  // namespace ssg::control
