#include "ssg/perception/box_frame.h"

#include <gtest/gtest.h>

namespace ssg::perception {
namespace {

Eigen::Matrix3d YawAxes(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Tests the rule of section 3.3.1: z is the axis closest to the table normal whatever
// the order and sign of the axes given, x along the shorter side, y = z x x.
TEST(BoxFrameTest, ZFollowsTheNormalXTheShorterSide) {
  Eigen::Matrix3d axes;
  const Eigen::Matrix3d R = YawAxes(0.3);
  axes << R.col(2), -R.col(1), R.col(0);  // z first, y flipped, x last
  const OrientedBox b = MakeBoxFrame({1, 2, 3}, axes, Eigen::Vector3d(0.05, 0.18, 0.14),
                                     Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.01);
  EXPECT_DOUBLE_EQ(b.h_m, 0.05);
  EXPECT_DOUBLE_EQ(b.w_m, 0.14);
  EXPECT_DOUBLE_EQ(b.l_m, 0.18);
  EXPECT_TRUE(b.pose.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(b.pose.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(b.yaw_rad(), 0.3, 1e-12);
  EXPECT_TRUE(b.pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(BoxFrameTest, XPointsForwardSoYawStaysInHalfTurn) {
  const OrientedBox b = MakeBoxFrame({0, 0, 0}, YawAxes(2.5), Eigen::Vector3d(0.05, 0.2, 0.1),
                                     Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.01);
  EXPECT_NEAR(b.yaw_rad(), 2.5 - M_PI, 1e-12);
}

// Tests that nearly square boxes get the fixed axes: whichever side measures shorter
// this frame, x is the side closest to the reference axis, so the frame does not flip.
TEST(BoxFrameTest, NearlySquareBoxesKeepFixedAxes) {
  for (Eigen::Vector3d sides :
       {Eigen::Vector3d(0.065, 0.067, 0.05), Eigen::Vector3d(0.067, 0.065, 0.05)}) {
    const OrientedBox b = MakeBoxFrame({0, 0, 0}, YawAxes(1.4), sides, Eigen::Vector3d::UnitZ(),
                                       Eigen::Vector3d::UnitX(), 0.01);
    EXPECT_NEAR(b.yaw_rad(), 1.4 - M_PI / 2, 1e-12);
    // w <= l whichever side the fixed x falls on: here both are reported as the mean.
    EXPECT_LE(b.w_m, b.l_m);
    EXPECT_NEAR(b.w_m + b.l_m, 0.132, 1e-12);
    EXPECT_NEAR(b.h_m, 0.05, 1e-12);
  }
}

}  // namespace
}  // namespace ssg::perception
