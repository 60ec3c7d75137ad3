#include "ssg/perception/self_filter.h"

#include <gtest/gtest.h>

namespace ssg::perception {
namespace {

TEST(SelfFilterTest, CapsuleAndBoxContainTheirPointsWithPadding) {
  RobotShapes s;
  s.capsules.push_back({{0, 0, 0}, {0, 0, 0.4}, 0.05});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.6, 0, 0.05);
  s.boxes.push_back({X, {0.04, 0.06, 0.02}});
  SelfFilter f(0.01);
  f.set_shapes(s);
  EXPECT_TRUE(f.Contains({0.055, 0, 0.2}));  // within radius + padding
  EXPECT_FALSE(f.Contains({0.065, 0, 0.2}));
  EXPECT_TRUE(f.Contains({0, 0, 0.455}));  // beyond the end: the round cap
  EXPECT_FALSE(f.Contains({0.05, 0, 0.455}));
  // Along the box's rotated x axis, 0.045 out: inside with 1 cm padding.
  const Eigen::Vector3d x_axis = X.linear().col(0);
  EXPECT_TRUE(f.Contains(X.translation() + 0.045 * x_axis));
  EXPECT_FALSE(f.Contains(X.translation() + 0.055 * x_axis));
  EXPECT_FALSE(SelfFilter().Contains({0, 0, 0}));  // no shapes, nothing removed
}

}  // namespace
}  // namespace ssg::perception
