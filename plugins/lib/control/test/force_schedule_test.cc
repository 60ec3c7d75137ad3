#include "ssg/control/force_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ssg::control {
namespace {

// Tests the two requirements of section 3.3.3: 1 N at the table, about 5 N at most.
TEST(ForceScheduleTest, OneNewtonAtTheTableAndAboutFiveAtMost) {
  const ForceSchedule f;
  EXPECT_DOUBLE_EQ(f.ForceAt(0.0), 1.0);
  EXPECT_NEAR(f.max_force_n(), 4.925, 1e-3);  // 2^2.3
  EXPECT_NEAR(f.max_force_n(), 5.0, 0.1);
}

// Tests f = 2^h with h in centimetres below the saturation (Fig. 3.16).
TEST(ForceScheduleTest, IsTwoToTheHeightInCentimetres) {
  const ForceSchedule f;
  EXPECT_NEAR(f.ForceAt(0.01), 2.0, 1e-12);
  EXPECT_NEAR(f.ForceAt(0.005), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f.ForceAt(0.02), 4.0, 1e-12);
}

TEST(ForceScheduleTest, SaturatesAboveTwoPointThreeAndNeverFallsBelowOne) {
  const ForceSchedule f;
  EXPECT_NEAR(f.ForceAt(0.023), f.max_force_n(), 1e-12);
  EXPECT_NEAR(f.ForceAt(0.05), f.max_force_n(), 1e-12);  // the pre-grasp height, eq. 3.3.3
  EXPECT_NEAR(f.ForceAt(1.0), f.max_force_n(), 1e-12);
  EXPECT_DOUBLE_EQ(f.ForceAt(-0.002), 1.0);
  EXPECT_LT(f.ForceAt(0.0229), f.max_force_n());
}

TEST(ForceScheduleTest, UnitIsAParameter) {
  ForceSchedule::Params p;
  p.h_unit_m = 0.1;  // decimetres
  const ForceSchedule f(p);
  EXPECT_NEAR(f.ForceAt(0.1), 2.0, 1e-12);
  p.h_unit_m = 0.0;
  EXPECT_THROW(ForceSchedule{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ssg::control
