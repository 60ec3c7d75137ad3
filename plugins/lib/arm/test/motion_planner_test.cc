#include "ssg/arm/motion_planner.h"

#include <gtest/gtest.h>

#include "ssg/arm/arm_error.h"
#include "ssg/arm/scene.h"

namespace ssg::arm {
namespace {

class MotionPlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { MotionPlanner::SeedRandomness(11); }

  // Re-checks a path on the real, unpadded geometry at 5x the planner's resolution.
  bool FreeWithoutPadding(const std::vector<EnvironmentBox>& scene,
                          const std::vector<JointVector>& path) const {
    CollisionOptions o;
    o.robot_padding_m = 0.0;
    CollisionWorld exact(model_, o);
    exact.SetEnvironment(scene);
    return IsPathCollisionFree(exact, path, 0.002);
  }

  RobotModel model_ = RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF);
};

// Tests home -> pre-grasp: success, the ends are the request's, and the path is free
// when re-checked at 5x finer resolution than the planner used.
TEST_F(MotionPlannerTest, PlansHomeToPreGrasp) {
  CollisionWorld world(model_);
  const ObjectBox box = ObjectOnTable(0.75, 0.1, 0.3, 0.05, 0.12, 0.05);
  const auto scene = MakeScene({}, {box}, 0);
  world.SetEnvironment(scene);
  const PreGraspResult g =
      SolvePreGrasp(model_, ApproachAxis::kObjectX, box,
                    [&](const JointVector& q) { return world.IsCollisionFree(q); });
  ASSERT_TRUE(g.success) << g.detail;
  MotionPlanner planner(&world);
  const PlanResult r = planner.Plan(HomePosition(), g.q, {});
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.path.front(), HomePosition());
  EXPECT_EQ(r.path.back(), g.q);
  EXPECT_GT(r.collision_checks, 0u);
  EXPECT_NEAR(r.path_length_rad, PathLength(r.path), 1e-12);
  EXPECT_TRUE(FreeWithoutPadding(scene, r.path));
}

// Tests a scene where the straight motion is blocked, so RRTConnect has to work: a
// 0.6 m tall radial wall at 45° between the home pose and a goal on the robot's left,
// which the joint-space straight line (q1 from 0 to 1.4) would sweep through.
TEST_F(MotionPlannerTest, PlansAroundAnObstacle) {
  CollisionWorld world(model_);
  const JointVector goal = (JointVector() << 1.4, 0.6, 0, -1.2, 0, 1.2, 0).finished();
  const ObjectBox wall =
      ObjectOnTable(0.55 * M_SQRT1_2, 0.55 * M_SQRT1_2, -M_PI / 4, 0.04, 0.6, 0.6);
  const auto scene = MakeScene({}, {wall}, -1);
  world.SetEnvironment(scene);
  ASSERT_TRUE(world.IsCollisionFree(goal)) << world.DescribeCollision(goal);
  MotionPlanner planner(&world);
  PlannerOptions o;
  o.timeout_s = 5.0;
  const PlanResult r = planner.Plan(HomePosition(), goal, o);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_FALSE(r.direct);
  EXPECT_GT(r.path.size(), 2u);
  EXPECT_TRUE(FreeWithoutPadding(scene, r.path));
}

TEST_F(MotionPlannerTest, ReportsStartInCollision) {
  CollisionWorld world(model_);
  world.SetEnvironment(MakeScene({}, {}, -1));
  JointVector start = JointVector::Zero();
  start[1] = 2.0;
  MotionPlanner planner(&world);
  const PlanResult r = planner.Plan(start, HomePosition(), {});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("start in collision"), std::string::npos) << r.failure;
}

TEST_F(MotionPlannerTest, RefusesBadRequests) {
  CollisionWorld world(model_);
  MotionPlanner planner(&world);
  PlannerOptions o;
  o.planner = "FMT";
  EXPECT_THROW(planner.Plan(HomePosition(), FinalPosition(), o), ArmError);
  JointVector bad = HomePosition();
  bad[2] = NAN;
  EXPECT_THROW(planner.Plan(bad, FinalPosition(), {}), ArmError);
  bad[2] = 4.0;
  EXPECT_THROW(planner.Plan(HomePosition(), bad, {}), ArmError);
}

// Tests the baseline configuration (OMPL defaults, no direct shortcut, full
// simplification) also produces a free path.
TEST_F(MotionPlannerTest, OmplDefaultsAlsoWork) {
  CollisionOptions plain;
  plain.bounding_sphere_culling = false;
  CollisionWorld world(model_, plain);
  world.SetEnvironment(MakeScene({}, {}, -1));
  MotionPlanner planner(&world);
  PlannerOptions o;
  o.try_direct = false;
  o.simplify = "ompl_default";
  const PlanResult r = planner.Plan(HomePosition(), FinalPosition(), o);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_TRUE(FreeWithoutPadding(MakeScene({}, {}, -1), r.path));
}

}  // namespace
}  // namespace ssg::arm
