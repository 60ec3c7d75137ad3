#include "ssg/perception/ray_caster.h"

#include <gtest/gtest.h>

namespace ssg::perception {
namespace {

// Casts straight down from 1 m above the origin at a body centred at the origin.
RayHit CastDown(Shape shape, const Eigen::Vector3d& size, int axis = 2,
                const Eigen::Vector3d& from = {0, 0, 1}) {
  AnalyticRayCaster c;
  c.AddBody(shape, size, Eigen::Isometry3d::Identity(), axis);
  RayHit hit;
  EXPECT_TRUE(c.Cast(from, -Eigen::Vector3d::UnitZ(), 10, &hit));
  return hit;
}

TEST(RayCasterTest, EachShapeIsHitAtItsTop) {
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  EXPECT_NEAR(CastDown(Shape::kBox, size).distance_m, 0.85, 1e-9);
  EXPECT_NEAR(CastDown(Shape::kEllipsoid, size).distance_m, 0.85, 1e-9);
  EXPECT_NEAR(CastDown(Shape::kSphere, {0.2, 0.2, 0.2}).distance_m, 0.9, 1e-9);
  EXPECT_NEAR(CastDown(Shape::kCylinder, {0.1, 0.1, 0.3}).distance_m, 0.85, 1e-9);
  // Lying along y: the top is at half the z size.
  EXPECT_NEAR(CastDown(Shape::kCylinder, {0.1, 0.3, 0.1}, 1).distance_m, 0.95, 1e-9);
  EXPECT_NEAR(CastDown(Shape::kCapsule, {0.1, 0.1, 0.3}).distance_m, 0.85, 1e-9);
  EXPECT_NEAR(CastDown(Shape::kCapsule, {0.1, 0.3, 0.1}, 1).distance_m, 0.95, 1e-9);
}

TEST(RayCasterTest, NormalsPointOutwards) {
  EXPECT_TRUE(CastDown(Shape::kBox, {0.1, 0.1, 0.1}).normal.isApprox(Eigen::Vector3d::UnitZ()));
  // Off-centre on a sphere: the normal is the radial direction.
  const RayHit h = CastDown(Shape::kSphere, {0.2, 0.2, 0.2}, 2, {0.06, 0, 1});
  EXPECT_NEAR(h.normal.x(), 0.6, 1e-9);
  EXPECT_NEAR(h.normal.z(), 0.8, 1e-9);
}

// Tests a capsule's rounded end: a ray down through a point of its cap, off the
// cylinder part, meets the sphere of the cap.
TEST(RayCasterTest, CapsuleEndIsRound) {
  // Axis along x, 0.3 long, radius 0.05: the cap sphere is centred at x = 0.1.
  const RayHit h = CastDown(Shape::kCapsule, {0.3, 0.1, 0.1}, 0, {0.13, 0, 1});
  EXPECT_NEAR(h.distance_m, 1 - std::sqrt(0.05 * 0.05 - 0.03 * 0.03), 1e-9);
}

TEST(RayCasterTest, MissesAndTheNearestOfTwoBodies) {
  AnalyticRayCaster c;
  c.AddBody(Shape::kBox, {0.1, 0.1, 0.1}, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.5);
  const int top = c.AddBody(Shape::kSphere, {0.1, 0.1, 0.1}, up);
  RayHit hit;
  EXPECT_FALSE(c.Cast({1, 0, 1}, -Eigen::Vector3d::UnitZ(), 10, &hit));
  ASSERT_TRUE(c.Cast({0, 0, 1}, -Eigen::Vector3d::UnitZ(), 10, &hit));
  EXPECT_EQ(hit.body, top);
  EXPECT_NEAR(hit.distance_m, 0.45, 1e-9);
  EXPECT_FALSE(c.Cast({0, 0, 1}, -Eigen::Vector3d::UnitZ(), 0.4, &hit));
}

TEST(RayCasterTest, RotatedBoxIsHitOnItsRotatedFace) {
  AnalyticRayCaster c;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.AddBody(Shape::kBox, {0.2, 0.2, 0.2}, X);
  RayHit hit;
  ASSERT_TRUE(c.Cast({1, 0, 0}, -Eigen::Vector3d::UnitX(), 10, &hit));
  EXPECT_NEAR(hit.distance_m, 1 - 0.1 * std::sqrt(2.0), 1e-9);
}

// Tests that a compound object is cast part by part: rays down onto the bear's head
// and a leg hit their tops, one beside its legs the table.
TEST(RayCasterTest, CompoundIsCastPartByPart) {
  const ObjectCatalog c = ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  const Scene s = Scene::Parse("objects:\n  - {object: teddy_bear, x_m: 0.7, y_m: 0}\n", "s.yaml", c);
  AnalyticRayCaster caster;
  caster.AddScene(s, c);
  EXPECT_EQ(caster.num_bodies(), 7u);  // the table and six parts
  RayHit hit;
  const Eigen::Vector3d down(0, 0, -1);
  const double top = -0.02 + 0.173;
  ASSERT_TRUE(caster.Cast({0.7, 0.0, 1.0}, down, 2.0, &hit));  // the head's crown
  EXPECT_NEAR(hit.distance_m, 1.0 - top, 1e-9);
  ASSERT_TRUE(caster.Cast({0.72, 0.08, 1.0}, down, 2.0, &hit));  // the right leg's top
  EXPECT_NEAR(hit.distance_m, 1.0 - (-0.02 + 0.06), 1e-9);
  ASSERT_TRUE(caster.Cast({0.79, 0.09, 1.0}, down, 2.0, &hit));  // beside the legs
  EXPECT_NEAR(hit.distance_m, 1.02, 1e-9);
  EXPECT_EQ(hit.body, 0);
}

}  // namespace
}  // namespace ssg::perception
