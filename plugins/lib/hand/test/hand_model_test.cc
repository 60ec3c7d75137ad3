#include "ssg/hand/hand_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ssg::hand {
namespace {

TEST(HandModelTest, StraightFingerHasTheLengthOfTable31) {
  const HandModel model;
  const HandGeometry& g = model.geometry();
  // 4 rigid modules of 23 mm and 3 flexible of 17.5 mm: 144.5 mm against the 144 mm of Table 3.1.
  EXPECT_NEAR(g.FingerLength(), 0.1445, 1e-12);
  // Measured along the backbone, from where it starts (FingerRoot), not from the dovetail
  // axis: the backbone runs along y from the root whatever the dovetail angle.
  const double theta = 0.3;
  const FingerPose open = model.Finger(Side::kLeft, theta, 0.0);
  const Eigen::Vector3d root = model.FingerRoot(Side::kLeft, theta);
  EXPECT_LT((open.nodes_m.front() - root).norm(), 1e-15);
  EXPECT_NEAR((open.tip_m - root).norm(), 0.1445, 1e-12);
  EXPECT_NEAR((open.tip_m - root).normalized().y(), 1.0, 1e-12);
  // The root is dovetail_offset_m (15 mm) off the dovetail axis, across the backbone,
  // against the bend direction (docs/hand.md, "Dovetail offset").
  const Eigen::Vector3d off = root - model.FingerBase(Side::kLeft);
  EXPECT_NEAR(off.norm(), 0.015, 1e-12);
  EXPECT_NEAR(off.y(), 0.0, 1e-15);
  EXPECT_NEAR(off.dot(HandModel::BendDirection(theta)), -0.015, 1e-12);
}

// Tests that bending keeps every module's length (arcs have their arc length) and
// moves the tip along the bend direction of the dovetail angle.
TEST(HandModelTest, BendingPreservesModuleLengthsAndFollowsTheDovetailAngle) {
  const HandModel model;
  const HandGeometry& g = model.geometry();
  const double theta = M_PI / 2;
  const FingerPose closed = model.Finger(Side::kLeft, theta, 1.0);
  ASSERT_EQ(closed.nodes_m.size(), 8u);
  for (size_t k = 1; k < closed.nodes_m.size(); k += 2) {
    EXPECT_NEAR((closed.nodes_m[k] - closed.nodes_m[k - 1]).norm(), g.rigid_length_m, 1e-12);
  }
  // A chord of an arc of angle β and length L is 2 L sin(β/2)/β.
  const double beta = g.flex_max_bend_rad;
  const double chord = 2 * g.flex_length_m * std::sin(beta / 2) / beta;
  EXPECT_NEAR((closed.nodes_m[2] - closed.nodes_m[1]).norm(), chord, 1e-12);
  // θ = π/2 bends the left finger towards +x, in the plane z = base z (its root is
  // 15 mm further out, at -x, in the same plane).
  const Eigen::Vector3d d = closed.tip_m - model.FingerRoot(Side::kLeft, theta);
  EXPECT_GT(d.x(), 0.03);
  EXPECT_NEAR(d.z(), 0.0, 1e-12);
  EXPECT_NEAR(HandModel::BendDirection(0.0).z(), -1.0, 1e-15);
}

// Tests that equal per-module bends are the free closing motion, and that the number of
// bends is checked.
TEST(HandModelTest, FingerWithEqualBendsIsTheFreeClosure) {
  const HandModel model;
  const double b = 0.4 * model.geometry().flex_max_bend_rad;
  const FingerPose a = model.Finger(Side::kRight, -M_PI / 4, 0.4);
  const FingerPose c = model.FingerWithBends(Side::kRight, -M_PI / 4, {b, b, b});
  ASSERT_EQ(a.nodes_m.size(), c.nodes_m.size());
  for (size_t k = 0; k < a.nodes_m.size(); ++k) {
    EXPECT_LT((a.nodes_m[k] - c.nodes_m[k]).norm(), 1e-15);
  }
  EXPECT_THROW(model.FingerWithBends(Side::kLeft, 0.0, {0.1, 0.1}), HandError);
}

// Tests the placement of docs/hand.md: bases on the palm face, inside the wrist.
TEST(HandModelTest, FingerBasesAreOnThePalmFaceInsideTheWrist) {
  const HandModel model;
  const HandGeometry& g = model.geometry();
  for (Side s : {Side::kLeft, Side::kRight}) {
    const Eigen::Vector3d b = model.FingerBase(s);
    EXPECT_EQ(b.y(), 0.0);
    EXPECT_LT(b.z() + 0.5 * g.rigid_height_m, g.wrist_height_m);
    EXPECT_LT(std::abs(b.x() - g.mid_plane_x_m) + 0.5 * g.finger_width_m, 0.5 * g.wrist_width_m);
  }
}

TEST(HandModelTest, ClosureWindsTheScoopOnlyAfterTheFingers) {
  const HandModel model;
  const ClosureState mid = model.FreeClosure(0.25);
  EXPECT_NEAR(mid.left, 0.5, 1e-12);
  EXPECT_EQ(mid.scoop, 0.0);
  const ClosureState late = model.FreeClosure(0.75);
  EXPECT_EQ(late.left, 1.0);
  EXPECT_NEAR(late.scoop, 0.5, 1e-12);
}

TEST(HandModelTest, TrackClosureStartsOpenAndEndsClosed) {
  const HandModel model;
  const auto c1 = *FindConfiguration("C1");
  const ClosureTracks tracks = model.TrackClosure(c1.setting, c1.reference_points, 11);
  ASSERT_EQ(tracks.points_m.size(), 3u);
  EXPECT_EQ(tracks.names[0], "left_tip");
  ASSERT_EQ(tracks.points_m[0].size(), 11u);
  EXPECT_NEAR((tracks.points_m[0].front() - model.Finger(Side::kLeft, 0, 0).tip_m).norm(), 0,
              1e-12);
  // Closed where each finger stops (ClosureStops), not at full bend: C3's fingers stop on
  // each other (C1's on the scoop: FingersStopOnTheScoopAndOnEachOther).
  const auto c3 = *FindConfiguration("C3");
  const HandModel::Stops stops = model.ClosureStops(c3.setting);
  ASSERT_LT(stops.left, 1.0);
  const ClosureTracks t3 = model.TrackClosure(c3.setting, c3.reference_points, 11);
  EXPECT_NEAR(
      (t3.points_m[0].back() - model.Finger(Side::kLeft, M_PI / 2, stops.left).tip_m).norm(), 0,
      1e-12);
}

// Tests the collisions of the closing motion. In C1 the fingers come down onto the scoop
// plate and stop there, at 63 % of their bend: their roots are the 15 mm dovetail offset
// above the dovetail axes (82 mm), at 97 mm, where they were before the offset, and they
// close exactly as on the geometry without the offset with the axes at 97 mm. (With the
// axes at 97 mm and the offset, the roots at 112 mm, they curled fully 27.5 mm above the
// plate; the simulated C1 fingers then missed the 33 mm banana.) In C3 they bend towards
// each other and stop where they meet (21 % of their bend, 13 % without the offset:
// their roots are 97 mm apart, not 67); in C2 (bends at ±45° in parallel planes,
// opposite ways) they pass each other and close fully.
TEST(HandModelTest, FingersStopOnTheScoopAndOnEachOther) {
  auto min_plate_distance = [](const HandModel& m, const FingerPose& pose) {
    const HandGeometry& g = m.geometry();
    double min_d = 1.0;
    for (const auto& n : m.SampleBackbone(pose, 0.001)) {
      const double dy = std::max({0.0, n.y() - g.scoop_length_m, -n.y()});
      min_d = std::min(min_d, std::hypot(dy, std::max(0.0, n.z())));
    }
    return min_d;
  };
  const HandModel model;
  const HandGeometry& g = model.geometry();
  EXPECT_NEAR(model.FingerRoot(Side::kLeft, 0.0).z(), 0.097, 1e-12);
  const HandModel::Stops c1 = model.ClosureStops({0.0, 0.0});
  EXPECT_NEAR(c1.left, 0.63, 0.01);
  EXPECT_NEAR(c1.left, c1.right, 1e-12);
  // The backbone is half a module from the plate (its top face or its front edge).
  EXPECT_NEAR(min_plate_distance(model, model.Finger(Side::kLeft, 0.0, c1.left)),
              0.5 * g.rigid_height_m, 0.001);

  // Without the offset and with the axes where C1's roots now are: the same C1 finger.
  HandGeometry no_offset = g;
  no_offset.dovetail_offset_m = 0.0;
  no_offset.finger_base_z_m = g.finger_base_z_m + g.dovetail_offset_m;
  const HandModel low(no_offset);
  const HandModel::Stops c1_no_offset = low.ClosureStops({0.0, 0.0});
  EXPECT_NEAR(c1_no_offset.left, c1.left, 1e-12);
  EXPECT_NEAR(c1_no_offset.right, c1.right, 1e-12);

  const HandModel::Stops c3 = model.ClosureStops({M_PI / 2, -M_PI / 2});
  EXPECT_NEAR(c3.left, 0.21, 0.01);
  EXPECT_NEAR(c3.left, c3.right, 1e-12);
  EXPECT_NEAR(low.ClosureStops({M_PI / 2, -M_PI / 2}).left, 0.13, 0.01);
  const FingerPose l = model.Finger(Side::kLeft, M_PI / 2, c3.left);
  const FingerPose r = model.Finger(Side::kRight, -M_PI / 2, c3.right);
  double gap = 1.0;
  for (const auto& p : model.SampleBackbone(l, 0.001))
    for (const auto& q : model.SampleBackbone(r, 0.001)) gap = std::min(gap, (p - q).norm());
  EXPECT_NEAR(gap, g.rigid_height_m, 0.004);

  const HandModel::Stops c2 = model.ClosureStops({3 * M_PI / 4, -M_PI / 4});
  EXPECT_EQ(c2.left, 1.0);
  EXPECT_EQ(c2.right, 1.0);
}

TEST(HandModelTest, InvalidGeometryIsRefusedWithTheFieldName) {
  HandGeometry g;
  g.finger_spacing_m = -0.01;
  try {
    HandModel model(g);
    FAIL() << "a negative spacing was accepted";
  } catch (const HandError& e) {
    EXPECT_NE(std::string(e.what()).find("finger_spacing_m"), std::string::npos) << e.what();
  }
  g = HandGeometry{};
  g.flex_max_bend_rad = std::nan("");
  EXPECT_THROW(HandModel{g}, HandError);
  g = HandGeometry{};
  g.dovetail_offset_m = -0.001;
  try {
    HandModel model(g);
    FAIL() << "a negative dovetail offset was accepted";
  } catch (const HandError& e) {
    EXPECT_NE(std::string(e.what()).find("dovetail_offset_m"), std::string::npos) << e.what();
  }
}

TEST(HandModelTest, NonFiniteSettingIsRefused) {
  const HandModel model;
  EXPECT_THROW(model.TrackClosure({std::nan(""), 0.0}, DefaultReferencePoints()), HandError);
  EXPECT_THROW(model.TrackClosure({0.0, 0.0}, DefaultReferencePoints(), 1), HandError);
}

}  // namespace
}  // namespace ssg::hand
