#include "ssg/hand/grasp_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

// Tests Table 3.2 with the default contact model (wrapped fingers, scoop and palm, hard
// finger, G in mm): the best-ranked setting of each object is the thesis's choice.
// Sphere: C1 first and the GII falls as the fingers turn, as in the thesis. Cylinder:
// C2 first by 16 %, because its two fingertips touch the cylinder 10.6 cm apart in
// height (the left finger bends up, the right one down), about the cylinder's centre
// (z 0.135 and 0.029 around 0.080). With the dovetail axes at 97 mm it led by 11 % (the
// same spread, 15 mm higher); without the dovetail offset by 25 % with two phalanxes
// per finger (the offset carries the C2 fingers 10.6 mm further out and only the distal
// phalanxes now reach it). Cuboid: C3 first, but the four settings are within 1.8 % and
// C3 leads (7π/12, -5π/12) by 0.01 % (its GII is set by the 8 scoop and palm contacts;
// docs/hand.md): a tie, not a reproduction of the thesis's 12 % lead, which the bounds
// below keep visible.
TEST(GraspAnalysisTest, Table32BestSettingIsTheThesisChoiceForEachObject) {
  const auto rows = ReproduceTable32(HandModel{});
  ASSERT_EQ(rows.size(), 12u);
  for (const auto& r : rows) {
    EXPECT_TRUE(r.feasible) << r.object << " " << r.setting_text;
    EXPECT_GE(r.gii, 0.0);
    EXPECT_LE(r.gii, 1.0);
  }
  for (int i = 1; i < 4; ++i) {
    EXPECT_LT(rows[i].gii, rows[i - 1].gii) << rows[i].setting_text;
  }
  EXPECT_EQ(rows[0].setting_text, "0, 0");
  // 0.0263, 13 % under the thesis's 0.0304 (the value without the offset: the C1 fingers
  // are where they were then; 0.0282 with the axes at 97 mm): the millimetre reading of
  // SynGrasp's G.
  EXPECT_NEAR(rows[0].gii, 0.0304, 0.15 * 0.0304);

  EXPECT_EQ(rows[7].setting_text, "3π/4, -π/4");
  for (int i = 4; i < 7; ++i) EXPECT_GT(rows[7].gii, 1.15 * rows[i].gii) << rows[i].setting_text;
  EXPECT_EQ(rows[7].left_contacts, 1);
  EXPECT_EQ(rows[7].right_contacts, 1);

  EXPECT_EQ(rows[8].setting_text, "π/2, -π/2");
  for (int i = 9; i < 12; ++i) {
    EXPECT_GT(rows[8].gii, rows[i].gii) << rows[i].setting_text;
    EXPECT_LT(rows[8].gii, 1.02 * rows[i].gii) << rows[i].setting_text;
  }
  EXPECT_LT(rows[8].gii, 1.001 * rows[9].gii);  // (7π/12, -5π/12): within 0.1 %
}

// Tests what the ranking rests on. The unit does matter: in metres the cuboid's
// (2π/3, -π/6) beats C3. Wrapping no longer does (it did without the dovetail offset,
// when C2's fingers wrapped the cylinder with two phalanxes each and one contact per
// finger cut C2's lead to < 1 %): every finger of Table 3.2 now touches with one
// phalanx, one contact per finger keeps all three winners, C2's cylinder lead stays
// above 10 % (14.8 %; 9.9 % with the dovetail axes at 97 mm), and in metres C2 still
// wins the cylinder (docs/hand.md).
TEST(GraspAnalysisTest, Table32InMetresDiffersWithoutWrappingDoesNot) {
  const auto w = ReproduceTable32(HandModel{});
  for (const auto& r : w) {
    EXPECT_EQ(r.left_contacts, 1) << r.object << " " << r.setting_text;
    EXPECT_EQ(r.right_contacts, 1) << r.object << " " << r.setting_text;
  }
  ContactOptions metres;
  metres.length_unit_m = 1.0;
  const auto m = ReproduceTable32(HandModel{}, metres);
  EXPECT_LT(m[8].gii, m[10].gii);  // cuboid: (2π/3, -π/6) beats C3 in metres
  for (int i = 4; i < 7; ++i) EXPECT_GT(m[7].gii, m[i].gii) << m[i].setting_text;
  ContactOptions one;
  one.wrap_fingers = false;
  const auto o = ReproduceTable32(HandModel{}, one);
  for (int i = 1; i < 4; ++i) EXPECT_GT(o[0].gii, o[i].gii) << o[i].setting_text;
  for (int i = 4; i < 7; ++i) EXPECT_GT(o[7].gii, 1.10 * o[i].gii) << o[i].setting_text;
  for (int i = 9; i < 12; ++i) EXPECT_GT(o[8].gii, o[i].gii) << o[i].setting_text;
}

// Tests the wrapping finger: in free space it bends every module to the closed bend;
// around a 60 mm upright cylinder 45 mm out of the palm (the width of the Pasta Pack)
// the C2 right finger touches with three phalanxes, stops on the object (no phalanx
// more than 1 mm inside) and bends the blocked modules less. On the 40 mm cylinder of
// Table 3.2 (35 mm out) only its distal phalanx reaches (two phalanxes without the
// dovetail offset, which moves this finger 10.6 mm further out).
TEST(GraspAnalysisTest, WrappedFingerTouchesWithEveryPhalanxThatReachesTheObject) {
  const HandModel model;
  const HandGeometry& g = model.geometry();
  const Shape far = Shape::Sphere({1.0, 1.0, 1.0}, 0.01);
  const FingerWrap free = WrapFingerOn(model, Side::kLeft, 0.0, far);
  EXPECT_FALSE(free.touched);
  for (double b : free.bends_rad) EXPECT_NEAR(b, g.flex_max_bend_rad, 1e-12);

  const Shape cylinder = Shape::Cylinder({g.mid_plane_x_m, 0.045, 0.08}, 0.03, 0.16);
  const FingerWrap w = WrapFingerOn(model, Side::kRight, -M_PI / 4, cylinder);
  ASSERT_EQ(w.contacts.size(), 3u);
  EXPECT_EQ(w.phalanges, (std::vector<int>{1, 2, 3}));
  const FingerPose pose = model.FingerWithBends(Side::kRight, -M_PI / 4, w.bends_rad);
  for (const auto& q : model.SampleBackbone(pose, 0.001)) {
    EXPECT_GT(cylinder.SignedDistance(q), 0.5 * g.rigid_height_m - 0.001);
  }
  for (const auto& c : w.contacts) EXPECT_NEAR(cylinder.SignedDistance(c.position_m), 0.0, 1e-9);
  EXPECT_LT(w.bends_rad.front(), g.flex_max_bend_rad - 0.05);

  const Shape table32 = Shape::Cylinder({g.mid_plane_x_m, 0.035, 0.08}, 0.02, 0.16);
  const FingerWrap t = WrapFingerOn(model, Side::kRight, -M_PI / 4, table32);
  ASSERT_TRUE(t.touched);
  EXPECT_EQ(t.phalanges, (std::vector<int>{3}));
}

// Tests the support contacts: the cuboid (150 mm long) stands against the palm and on
// the whole scoop: 4 corners on the scoop, 4 on the palm.
TEST(GraspAnalysisTest, SupportContactsAreThePatchCorners) {
  const HandModel model;
  const double x = model.geometry().mid_plane_x_m;
  const Shape cuboid = Shape::Box({x, 0.075, 0.065}, {0.030, 0.150, 0.130});
  const GraspOnObject g = CloseOnObject(model, {M_PI / 2, -M_PI / 2}, cuboid);
  EXPECT_EQ(g.support_contacts, 8);
  // The scoop's four first, then the palm's.
  const size_t first = g.contacts.size() - 8;
  for (size_t i = first; i < first + 4; ++i) {
    EXPECT_NEAR(g.contacts[i].position_m.z(), 0.0, 1e-12);
    EXPECT_LE(g.contacts[i].position_m.y(), model.geometry().scoop_length_m + 1e-12);
    EXPECT_NEAR(g.contacts[i].frame.col(0).z(), 1.0, 1e-12);
  }
  for (size_t i = first + 4; i < first + 8; ++i) {
    EXPECT_NEAR(g.contacts[i].position_m.y(), 0.0, 1e-12);
    EXPECT_LE(g.contacts[i].position_m.z(), model.geometry().wrist_height_m + 1e-12);
    EXPECT_NEAR(g.contacts[i].frame.col(0).y(), 1.0, 1e-12);
  }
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
