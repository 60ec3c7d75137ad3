#include "ssg/gripper/ideal_servo_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ssg::gripper {
namespace {

// Tests the no-load speed: a long move runs at 684 deg/s, the MX-28's figure.
TEST(IdealServoBackendTest, FreeMoveRunsAtTheNoLoadSpeed) {
  IdealServoBackend::MotorModel m;
  m.free_load_nm_per_rad = 0.0;
  IdealServoBackend b(m, m);
  b.SetGoalPosition(Motor::kFinger, 5.0);
  for (int i = 0; i < 100; ++i) b.Update(0.001);  // 0.1 s, still far from the goal
  EXPECT_NEAR(b.PresentPosition(Motor::kFinger), 0.1 * 684.0 * M_PI / 180.0, 1e-9);
  for (int i = 0; i < 2000; ++i) b.Update(0.001);
  EXPECT_NEAR(b.PresentPosition(Motor::kFinger), 5.0, 1e-6);  // and settles on the goal
  EXPECT_DOUBLE_EQ(b.PresentPosition(Motor::kScoop), 0.0);    // the other motor is untouched
}

// Tests torque saturation: against a stiff object the load settles at the torque limit.
TEST(IdealServoBackendTest, LoadSaturatesAtTheTorqueLimit) {
  IdealServoBackend b;
  b.set_obstacle(Motor::kFinger, IdealServoBackend::Obstacle{1.0, 20.0});
  b.SetTorqueLimit(Motor::kFinger, 1.8);
  b.SetGoalPosition(Motor::kFinger, 4.0);
  double max_load = 0;
  for (int i = 0; i < 3000; ++i) {
    b.Update(0.001);
    max_load = std::max(max_load, b.PresentLoad(Motor::kFinger));
  }
  EXPECT_NEAR(b.PresentLoad(Motor::kFinger), 1.8, 1e-3);
  EXPECT_LE(max_load, 1.8 + 1e-9);  // never above the limit, even with a 20 N*m/rad object
  EXPECT_LT(b.PresentPosition(Motor::kFinger), 1.1);
  // Raising the limit above the stall torque is clamped to the MX-28's 3.1 N*m.
  b.SetTorqueLimit(Motor::kFinger, 10.0);
  EXPECT_DOUBLE_EQ(b.torque_limit(Motor::kFinger), 3.1);
}

TEST(IdealServoBackendTest, IsDeterministic) {
  IdealServoBackend a, b;
  for (auto* x : {&a, &b}) {
    x->set_obstacle(Motor::kFinger, IdealServoBackend::Obstacle{1.2, 3.0});
    x->SetGoalPosition(Motor::kFinger, 3.0);
    for (int i = 0; i < 777; ++i) x->Update(0.002);
  }
  EXPECT_EQ(a.PresentPosition(Motor::kFinger), b.PresentPosition(Motor::kFinger));
  EXPECT_EQ(a.PresentLoad(Motor::kFinger), b.PresentLoad(Motor::kFinger));
}

}  // namespace
}  // namespace ssg::gripper
