#include "ssg/arm/grasp_planning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ssg/arm/arm_error.h"
#include "ssg/arm/gripper_geometry.h"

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

// Tests the second standoff (docs/arm.md, "Objects wider than the open fingers"): the open
// C2 fingers collide with a 72 mm bottle at the thesis's 0.1 m; with clear_standoff_m the
// pre-grasp is planned 0.16 m from it, the path ends there, and the plan says so. Without
// it the answer stays in_collision; an object that fits keeps the thesis's standoff.
TEST_F(GraspPlanningTest, ClearStandoffWhenTheOpenFingersCollide) {
  world_.SetFingerShapes(OpenFingerShapes(3 * M_PI / 4, -M_PI / 4));
  const std::vector<ObjectBox> bottle{ObjectOnTable(0.7, 0.0, 0.3, 0.072, 0.072, 0.237)};
  const GraspPlan thesis =
      PlanToPreGrasp("C2", bottle, 0, HomePosition(), {}, {}, {}, &world_, &planner_);
  EXPECT_FALSE(thesis.success);
  EXPECT_EQ(thesis.failure, "in_collision") << thesis.detail;
  const GraspPlan clear = PlanToPreGrasp("C2", bottle, 0, HomePosition(), {}, {}, {}, &world_,
                                         &planner_, kThesisPreGraspStandoffM, 0.16);
  ASSERT_TRUE(clear.success) << clear.failure << ": " << clear.detail;
  EXPECT_DOUBLE_EQ(clear.standoff_m, 0.16);
  EXPECT_NE(clear.detail.find("standoff 0.100 m"), std::string::npos) << clear.detail;
  const Eigen::Vector3d p_end = model_.CalcHandPose(clear.plan.path.back()).translation();
  const Eigen::Vector3d p_pre =
      PreGraspPose(ApproachAxis::kObjectY, bottle[0], clear.pre_grasp.side, 0.16).translation();
  EXPECT_LT((p_end - p_pre).norm(), 1e-5);
  const std::vector<ObjectBox> thin{ObjectOnTable(0.7, 0.0, 0.3, 0.05, 0.05, 0.185)};
  const GraspPlan fits = PlanToPreGrasp("C2", thin, 0, HomePosition(), {}, {}, {}, &world_,
                                        &planner_, kThesisPreGraspStandoffM, 0.16);
  ASSERT_TRUE(fits.success) << fits.failure << ": " << fits.detail;
  EXPECT_DOUBLE_EQ(fits.standoff_m, kThesisPreGraspStandoffM);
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
