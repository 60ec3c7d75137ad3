#include "ssg/arm/grasp_planning.h"

#include <gtest/gtest.h>

#include "ssg/arm/arm_error.h"

namespace ssg::arm {
namespace {

class GraspPlanningTest : public ::testing::Test {
 protected:
  RobotModel model_ = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
  CollisionWorld world_{model_};
  MotionPlanner planner_{&world_};
};

// Tests home -> pre-grasp with another object on the table: the pre-grasp pose is
// reached (FK of the path's end) and the solution keeps off the joint limits.
TEST_F(GraspPlanningTest, PlansToPreGraspAmongObstacles) {
  const std::vector<ObjectBox> objects{ObjectOnTable(0.72, 0.05, 0.4, 0.06, 0.12, 0.08),
                                       ObjectOnTable(0.55, -0.25, 0.0, 0.08, 0.1, 0.2)};
  const GraspPlan r =
      PlanToPreGrasp("C1", objects, 0, HomePosition(), {}, {}, {}, &world_, &planner_);
  ASSERT_TRUE(r.success) << r.failure << ": " << r.detail;
  const Eigen::Isometry3d X = model_.CalcHandPose(r.plan.path.back());
  EXPECT_LT((X.translation() - r.pre_grasp.X_base_hand.translation()).norm(), 1e-5);
  const JointVector margin = (r.pre_grasp.q - model_.lower_limits())
                                 .cwiseMin(model_.upper_limits() - r.pre_grasp.q);
  EXPECT_GT(margin.minCoeff(), 0.05) << r.pre_grasp.q.transpose();
}

TEST_F(GraspPlanningTest, UnreachableIsTyped) {
  const GraspPlan r = PlanToPreGrasp("C2", {ObjectOnTable(1.9, 0, 0, 0.06, 0.12, 0.08)}, 0,
                                     HomePosition(), {}, {}, {}, &world_, &planner_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "unreachable");
}

TEST_F(GraspPlanningTest, RefusesBadTarget) {
  EXPECT_THROW(PlanToPreGrasp("C1", {}, 0, HomePosition(), {}, {}, {}, &world_, &planner_),
               ArmError);
  EXPECT_THROW(PlanToPreGrasp("C9", {ObjectOnTable(0.7, 0, 0, 0.06, 0.12, 0.08)}, 0,
                              HomePosition(), {}, {}, {}, &world_, &planner_),
               ArmError);
}

// Tests the move to q_final with the object on the scoop: it is part of the robot, so
// the path must be free with it attached, re-checked finely.
TEST_F(GraspPlanningTest, CarriesObjectToFinal) {
  const std::vector<ObjectBox> objects{ObjectOnTable(0.72, 0.05, 0.4, 0.06, 0.12, 0.08)};
  const GraspPlan to = PlanToPreGrasp("C1", objects, 0, HomePosition(), {}, {}, {}, &world_, &planner_);
  ASSERT_TRUE(to.success) << to.detail;
  const GraspPlan back = PlanCarryToFinal("C1", objects, 0, to.pre_grasp.q, {}, {}, &world_, &planner_);
  ASSERT_TRUE(back.success) << back.detail;
  EXPECT_EQ(back.plan.path.back(), FinalPosition());
  world_.SetEnvironment(MakeScene({}, {}, -1));
  world_.AttachToHand(CarriedObjectInHand("C1", objects[0]));
  EXPECT_TRUE(IsPathCollisionFree(world_, back.plan.path, 0.002));
  // The carried box lies on the scoop in front of the palm, its x along {H} y for C1.
  const EnvironmentBox c = CarriedObjectInHand("C1", objects[0]);
  EXPECT_NEAR(c.X_base_box.translation().y(), 0.03 + 0.002, 1e-12);
  EXPECT_NEAR(c.X_base_box.translation().z(), 0.04 + 0.002, 1e-12);
  EXPECT_NEAR(std::abs(c.X_base_box.linear().col(0).dot(Eigen::Vector3d::UnitY())), 1.0, 1e-12);
}

}  // namespace
}  // namespace ssg::arm
