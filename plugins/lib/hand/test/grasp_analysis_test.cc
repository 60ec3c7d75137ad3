#include "ssg/hand/grasp_analysis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ssg::hand {
namespace {

TEST(GraspAnalysisTest, SignedDistancesOfTheShapes) {
  const Shape s = Shape::Sphere({0, 0, 0}, 0.035);
  EXPECT_NEAR(s.SignedDistance({0.05, 0, 0}), 0.015, 1e-15);
  EXPECT_NEAR(s.SignedDistance({0, 0, 0}), -0.035, 1e-15);
  const Shape c = Shape::Cylinder({0, 0, 0.08}, 0.02, 0.16);
  EXPECT_NEAR(c.SignedDistance({0.03, 0, 0.08}), 0.01, 1e-15);
  EXPECT_NEAR(c.SignedDistance({0, 0, 0.17}), 0.01, 1e-15);
  const Shape b = Shape::Box({0, 0, 0}, {0.03, 0.15, 0.13});
  EXPECT_NEAR(b.SignedDistance({0.025, 0, 0}), 0.01, 1e-15);
  EXPECT_NEAR(b.SignedDistance({0.025, 0.085, 0}), std::hypot(0.01, 0.01), 1e-15);
  EXPECT_LT((b.OutwardNormal({0.02, 0.0, 0.0}) - Eigen::Vector3d::UnitX()).norm(), 1e-6);
}

// Tests that a finger stops where it meets the object (within the bisection
// resolution) and the contact lies on the surface.
TEST(GraspAnalysisTest, FingerStopsOnTheSurface) {
  const HandModel model;
  const double x = model.geometry().mid_plane_x_m;
  const Shape sphere = Shape::Sphere({x, 0.035, 0.035}, 0.035);
  const FingerContact fc = CloseFingerOn(model, Side::kLeft, 0.0, sphere);
  ASSERT_TRUE(fc.touched);
  EXPECT_GT(fc.progress, 0.0);
  EXPECT_LT(fc.progress, 1.0);
  EXPECT_NEAR(sphere.SignedDistance(fc.contact.position_m), 0.0, 1e-9);
  // The finger backbone is then half a finger thickness (7.5 mm) from the surface.
  const FingerPose pose = model.Finger(Side::kLeft, 0.0, fc.progress);
  double min_d = 1.0;
  for (const auto& q : model.SampleBackbone(pose, 0.001))
    min_d = std::min(min_d, sphere.SignedDistance(q));
  EXPECT_NEAR(min_d, 0.0075, 0.0015);
}

// Tests the part of Table 3.2 this model reproduces: for the sphere C1 = (0, 0) ranks
// first and the GII falls as the fingers turn, as in the thesis. (The cylinder and the
// cuboid rankings are not reproduced: docs/hand.md.)
TEST(GraspAnalysisTest, Table32SphereRankingPutsC1First) {
  const auto rows = ReproduceTable32(HandModel{});
  ASSERT_EQ(rows.size(), 12u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].object, "sphere");
    EXPECT_TRUE(rows[i].feasible);
    if (i > 0) {
      EXPECT_LT(rows[i].gii, rows[i - 1].gii) << rows[i].setting_text;
    }
  }
  EXPECT_EQ(rows[0].setting_text, "0, 0");
  for (const auto& r : rows) {
    EXPECT_GE(r.gii, 0.0);
    EXPECT_LE(r.gii, 1.0);
  }
  EXPECT_EQ(rows[11].setting_text, "3π/4, -π/4");
}

TEST(GraspAnalysisTest, OpenFingerInsideAnObjectIsReported) {
  const HandModel model;
  const Shape huge = Shape::Box({0, 0.1, 0.1}, {0.5, 0.5, 0.5});
  const GraspOnObject g = CloseOnObject(model, {0, 0}, huge);
  EXPECT_TRUE(g.left.collides_when_open);
  EXPECT_FALSE(g.feasible);
}

}  // namespace
}  // namespace ssg::hand
