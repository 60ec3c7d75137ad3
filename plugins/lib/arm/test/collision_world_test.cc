#include "ssg/arm/collision_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ssg/arm/arm_error.h"
#include "ssg/arm/gripper_geometry.h"
#include "ssg/arm/scene.h"

namespace ssg::arm {
namespace {

class CollisionWorldTest : public ::testing::Test {
 protected:
  RobotModel model_ = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
};

TEST_F(CollisionWorldTest, ThesisPosesAreFree) {
  CollisionWorld world(model_);
  world.SetEnvironment(MakeScene({}, {}, -1));
  EXPECT_EQ(world.DescribeCollision(HomePosition()), "");
  EXPECT_EQ(world.DescribeCollision(FinalPosition()), "");
  EXPECT_EQ(world.DescribeCollision(JointVector::Zero()), "");
}

TEST_F(CollisionWorldTest, ArmIntoTableCollides) {
  CollisionWorld world(model_);
  world.SetEnvironment(MakeScene({}, {}, -1));
  JointVector q = JointVector::Zero();
  q[1] = 2.0;  // 115° from vertical: the forearm goes below the table top
  const std::string c = world.DescribeCollision(q);
  EXPECT_NE(c.find("table"), std::string::npos) << c;
}

// Tests self-collision: elbow and wrist folded to their limits bring the gripper back
// onto the upper arm.
TEST_F(CollisionWorldTest, FoldedArmSelfCollides) {
  CollisionWorld world(model_);
  JointVector q = JointVector::Zero();
  q[3] = -2.09;
  q[5] = 2.09;
  const std::string c = world.DescribeCollision(q);
  EXPECT_FALSE(c.empty());
  EXPECT_EQ(c.find("table"), std::string::npos) << c;
}

TEST_F(CollisionWorldTest, ObjectAtHandCollides) {
  CollisionWorld world(model_);
  const Eigen::Vector3d p = model_.CalcHandPose(HomePosition()).translation();
  ObjectBox box = ObjectOnTable(p.x(), p.y(), 0, 0.05, 0.05, 0.05);
  box.X_base_object.translation() = p;
  world.SetEnvironment(MakeScene({}, {box}, -1));
  EXPECT_NE(world.DescribeCollision(HomePosition()).find("gripper"), std::string::npos);
}

// Tests that bounding-sphere culling never changes a verdict.
TEST_F(CollisionWorldTest, CullingMatchesPlainFcl) {
  CollisionOptions plain;
  plain.bounding_sphere_culling = false;
  CollisionWorld fast(model_), slow(model_, plain);
  const auto scene = MakeScene(
      {},
      {ObjectOnTable(0.5, 0.1, 0.3, 0.06, 0.12, 0.1), ObjectOnTable(0.4, -0.3, 0, 0.1, 0.2, 0.3)},
      0);
  fast.SetEnvironment(scene);
  slow.SetEnvironment(scene);
  std::mt19937 rng(3);
  const JointVector lo = model_.lower_limits(), hi = model_.upper_limits();
  std::uniform_real_distribution<double> u(0, 1);
  int colliding = 0;
  for (int k = 0; k < 2000; ++k) {
    JointVector q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    const bool f = fast.IsCollisionFree(q);
    ASSERT_EQ(f, slow.IsCollisionFree(q)) << q.transpose();
    colliding += !f;
  }
  EXPECT_GT(colliding, 100);  // the sample exercised both verdicts
  EXPECT_LT(colliding, 1900);
  EXPECT_LT(fast.narrow_phase_calls(), slow.narrow_phase_calls() / 3);
}

// Tests that a carried object counts as part of the robot.
TEST_F(CollisionWorldTest, AttachedObjectMovesWithHand) {
  CollisionWorld world(model_);
  world.SetEnvironment(MakeScene({}, {}, -1));
  const JointVector q = HomePosition();
  EXPECT_TRUE(world.IsCollisionFree(q));
  const double hand_z = model_.CalcHandPose(q).translation().z();
  EnvironmentBox tall;
  tall.name = "carried";
  // A box on the scoop reaching down (along -{H} y at home, the hand points down) to the table.
  tall.size_m = Eigen::Vector3d(0.05, 2 * hand_z + 0.1, 0.05);
  tall.X_base_box.translation() = Eigen::Vector3d(0, tall.size_m.y() / 2, 0.03);
  world.AttachToHand(tall);
  EXPECT_NE(world.DescribeCollision(q).find("carried"), std::string::npos);
  world.DetachFromHand();
  EXPECT_TRUE(world.IsCollisionFree(q));
}

// Tests the open fingers on the hand: a thin post where the C2 left finger lies, 10 cm
// out of the palm, collides once the fingers are set, not before, and not after they
// are cleared; and C3's fingers, 82 mm apart, pass either side of a 5 cm post on the
// centre plane.
TEST_F(CollisionWorldTest, OpenFingersCollideWhereTheyLie) {
  const std::vector<Shape> c2 = OpenFingerShapes(3 * M_PI / 4, -M_PI / 4);
  if (c2.empty()) GTEST_SKIP() << "built without the hand library";
  ASSERT_EQ(c2.size(), 2u);
  CollisionWorld world(model_);
  const JointVector q = HomePosition();
  const Eigen::Isometry3d X_base_hand = model_.CalcHandPose(q);
  auto post_at = [&](const Eigen::Vector3d& p_hand, double side_m) {
    EnvironmentBox b;
    b.name = "post";
    b.X_base_box.linear() = X_base_hand.linear();
    b.X_base_box.translation() = X_base_hand * p_hand;
    b.size_m = Eigen::Vector3d(side_m, side_m, side_m);
    return b;
  };
  // The left finger's axis point 10 cm out: its root plus 0.1 m along {H} y.
  const Eigen::Vector3d on_left = c2[0].X_body_shape.translation() + Eigen::Vector3d(0, 0.028, 0);
  world.SetEnvironment({post_at(on_left, 0.01)});
  EXPECT_TRUE(world.IsCollisionFree(q));
  world.SetFingerShapes(c2);
  EXPECT_NE(world.DescribeCollision(q).find("gripper_finger_left"), std::string::npos);
  world.SetFingerShapes({});
  EXPECT_TRUE(world.IsCollisionFree(q));

  const double mid = GripperMidPlaneX();
  world.SetFingerShapes(OpenFingerShapes(M_PI / 2, -M_PI / 2));
  world.SetEnvironment({post_at({mid, 0.1, 0.097}, 0.05)});
  EXPECT_TRUE(world.IsCollisionFree(q)) << world.DescribeCollision(q);
  world.SetEnvironment({post_at({mid, 0.1, 0.097}, 0.09)});
  EXPECT_NE(world.DescribeCollision(q).find("gripper_finger"), std::string::npos);
}

TEST_F(CollisionWorldTest, RefusesBadBox) {
  CollisionWorld world(model_);
  EnvironmentBox b;
  b.name = "bad";
  b.size_m = Eigen::Vector3d(0.1, -0.1, 0.1);
  EXPECT_THROW(world.SetEnvironment({b}), ArmError);
}

}  // namespace
}  // namespace ssg::arm
