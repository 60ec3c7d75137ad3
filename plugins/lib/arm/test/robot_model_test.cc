#include "ssg/arm/robot_model.h"

#include <gtest/gtest.h>

#include <random>

#include "ssg/arm/arm_error.h"
#include "ssg/arm/gripper_geometry.h"

namespace ssg::arm {
namespace {

RobotModel Load() { return RobotModel::FromUrdfFile(SSG_ARM_TEST_URDF); }

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

TEST(RobotModelTest, LimitsAreTheIssueNumbers) {
  const RobotModel m = Load();
  const double pos_deg[] = {170, 120, 170, 120, 170, 120, 175};
  const double vel_deg[] = {98, 98, 100, 130, 140, 180, 180};
  const double effort[] = {176, 176, 110, 110, 110, 40, 40};
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(m.joints()[i].upper_rad, pos_deg[i] * M_PI / 180, 1e-6) << i;
    EXPECT_NEAR(m.joints()[i].lower_rad, -pos_deg[i] * M_PI / 180, 1e-6) << i;
    EXPECT_NEAR(m.joints()[i].velocity_radps, vel_deg[i] * M_PI / 180, 1e-6) << i;
    EXPECT_DOUBLE_EQ(m.joints()[i].effort_nm, effort[i]) << i;
  }
}

// Tests that the arm weighs the datasheet's 22.3 kg (appendix A.2) plus the sensor,
// adapter and gripper on body 7.
TEST(RobotModelTest, MassesArePlausible) {
  const RobotModel m = Load();
  double arm = 0;
  for (int b = 0; b < kNumJoints; ++b) arm += m.bodies()[b].mass_kg;
  arm += 0.3129;  // link 7 alone
  EXPECT_NEAR(arm, 22.3, 0.05);
  EXPECT_NEAR(m.bodies()[7].mass_kg, 0.3129 + 0.255 + 0.12 + 0.6, 1e-6);
}

// Tests that body 7 keeps its URDF links apart, with their frames and mass properties
// (the simulator splits body 7 at the F/T sensor).
TEST(RobotModelTest, Body7ListsItsLinksWithInertia) {
  const RobotModel m = Load();
  const auto& links = m.bodies()[7].links;
  std::vector<std::string> names;
  double mass = 0;
  for (const auto& l : links) {
    names.push_back(l.name);
    mass += l.mass_kg;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"iiwa_link_7", "iiwa_link_ee", "ft_sensor",
                                             "ssg_adapter", "ssg_hand"}));
  EXPECT_NEAR(mass, m.bodies()[7].mass_kg, 1e-12);
  EXPECT_TRUE(links[4].X_body_link.isApprox(m.X_7_hand(), 1e-12));
  EXPECT_NEAR((links[3].X_body_link.translation() - Eigen::Vector3d(0, 0, 0.0783)).norm(), 0,
              1e-12);
  EXPECT_NEAR(links[2].p_link_com_m.z(), 0.0167, 1e-12);
  EXPECT_NEAR(links[2].I_com_link_kgm2(2, 2), 0.000181, 1e-12);
  EXPECT_EQ(links[1].mass_kg, 0.0);
}

TEST(RobotModelTest, LinksHaveCapsules) {
  const RobotModel m = Load();
  for (int b = 1; b <= 6; ++b) {
    ASSERT_EQ(m.bodies()[b].shapes.size(), 1u) << b;
    EXPECT_EQ(m.bodies()[b].shapes[0].type, Shape::Type::kCapsule) << b;
  }
}

// Tests the hand-computed pose at q = 0: straight up, flange at 0.34 + 0.40 + 0.40 +
// 0.126 m, {H} 0.0333 + 0.015 + 0.085 m further, 0.0525 m along flange y and 0.032 m
// along -x.
TEST(RobotModelTest, ForwardKinematicsAtZero) {
  const RobotModel m = Load();
  const Eigen::Isometry3d F = m.CalcFlangePose(JointVector::Zero());
  EXPECT_TRUE(F.translation().isApprox(Eigen::Vector3d(0, 0, 1.266), 1e-12));
  EXPECT_TRUE(F.linear().isIdentity(1e-12));
  const Eigen::Isometry3d H = m.CalcHandPose(JointVector::Zero());
  EXPECT_NEAR((H.translation() - Eigen::Vector3d(-0.032, 0.0525, 1.3993)).norm(), 0, 1e-12);
  EXPECT_TRUE(H.linear().isApprox(Rx(M_PI / 2), 1e-12));
}

// Tests q2 = π/2: the whole arm turns about the shoulder's y axis to point along +x.
TEST(RobotModelTest, ForwardKinematicsShoulderHorizontal) {
  const RobotModel m = Load();
  JointVector q = JointVector::Zero();
  q[1] = M_PI / 2;
  const Eigen::Isometry3d H = m.CalcHandPose(q);
  EXPECT_NEAR((H.translation() - Eigen::Vector3d(0.926 + 0.1333, 0.0525, 0.34 + 0.032)).norm(), 0,
              1e-12);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).matrix() * Rx(M_PI / 2);
  EXPECT_TRUE(H.linear().isApprox(R, 1e-12));
}

// Tests q1 = π/2, q4 = -π/2: joint 4 turns about -y, so the forearm goes to +y after
// the base turned by π/2; {H} = (-0.0525, 0.526 + 0.1333, 0.74 + 0.032).
TEST(RobotModelTest, ForwardKinematicsElbowBent) {
  const RobotModel m = Load();
  JointVector q = JointVector::Zero();
  q[0] = M_PI / 2;
  q[3] = -M_PI / 2;
  const Eigen::Isometry3d H = m.CalcHandPose(q);
  EXPECT_NEAR((H.translation() - Eigen::Vector3d(-0.0525, 0.6593, 0.74 + 0.032)).norm(), 0, 1e-12);
}

// Tests that the thesis's q_home points the tool down, in front of the robot.
TEST(RobotModelTest, HomePosePointsDown) {
  const RobotModel m = Load();
  const JointVector q_home = (JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();
  const Eigen::Isometry3d F = m.CalcFlangePose(q_home);
  EXPECT_LT(F.linear().col(2).z(), -0.99);
  EXPECT_GT(F.translation().x(), 0.3);
}

TEST(RobotModelTest, JacobianMatchesFiniteDifferences) {
  const RobotModel m = Load();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = u(rng);
    const Jacobian J = m.CalcJacobian(q, m.X_7_hand());
    const Eigen::Isometry3d X0 = m.CalcHandPose(q);
    for (int i = 0; i < kNumJoints; ++i) {
      JointVector qh = q;
      qh[i] += h;
      const Eigen::Isometry3d X1 = m.CalcHandPose(qh);
      const Eigen::AngleAxisd dR(X1.linear() * X0.linear().transpose());
      const Eigen::Vector3d w = dR.axis() * dR.angle() / h;
      const Eigen::Vector3d v = (X1.translation() - X0.translation()) / h;
      EXPECT_LT((w - J.col(i).head<3>()).norm(), 1e-5) << "trial " << trial << " joint " << i;
      EXPECT_LT((v - J.col(i).tail<3>()).norm(), 1e-5) << "trial " << trial << " joint " << i;
    }
  }
}

TEST(RobotModelTest, RefusesBadJoints) {
  const RobotModel m = Load();
  EXPECT_THROW(m.ToJointVector({0, 0, 0}, "q"), ArmError);
  EXPECT_THROW(m.ToJointVector({0, 0, NAN, 0, 0, 0, 0}, "q"), ArmError);
  try {
    m.ToJointVector({0, 2.5, 0, 0, 0, 0, 0}, "--joints");
    FAIL();
  } catch (const ArmError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--joints"), std::string::npos) << e.what();
  }
}

TEST(RobotModelTest, RefusesBrokenUrdf) {
  EXPECT_THROW(RobotModel::FromUrdfString("<robot name='x'><link name='a'/></robot>", "x"),
               ArmError);
  EXPECT_THROW(RobotModel::FromUrdfString("not xml", "x"), ArmError);
  EXPECT_THROW(RobotModel::FromUrdfFile("/nonexistent.urdf"), ArmError);
}

// Tests that the URDF's {H} sits the gripper's wrist depth past the adapter, so that
// the URDF and GripperShapes() describe the same gripper.
TEST(RobotModelTest, HandFrameMatchesGripperGeometry) {
  const RobotModel m = Load();
  const Eigen::Vector3d p = m.X_7_flange().inverse() * m.X_7_hand().translation();
  EXPECT_NEAR(p.z(), 0.0333 + 0.015 + GripperWristDepth(), 1e-9);
  EXPECT_NEAR(p.x(), -GripperMidPlaneX(), 1e-9);
}

}  // namespace
}  // namespace ssg::arm
