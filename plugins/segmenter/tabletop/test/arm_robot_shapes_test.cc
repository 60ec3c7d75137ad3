#include "arm_robot_shapes.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ssg/arm/gripper_geometry.h"
#include "ssg/arm/scene.h"

namespace ssg::segmenter {
namespace {

// A point inside shape `s` posed at X (for sampling the solid).
Eigen::Vector3d SampleInside(const arm::Shape& s, const Eigen::Isometry3d& X, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = s.size_m.x();
  Eigen::Vector3d p;
  switch (s.type) {
    case arm::Shape::Type::kBox:
      p = Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).cwiseProduct(s.size_m / 2);
      break;
    case arm::Shape::Type::kSphere:
    case arm::Shape::Type::kCapsule:
    case arm::Shape::Type::kCylinder: {
      Eigen::Vector3d d;
      do d = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
      while (d.norm() > 1);
      p = r * d;
      if (s.type != arm::Shape::Type::kSphere) {
        if (s.type == arm::Shape::Type::kCylinder) p.z() = 0;
        p.z() += u(*rng) * s.size_m.y() / 2;
      }
      break;
    }
  }
  return X * p;
}

// Tests the conversion at three joint vectors: one self-filter primitive per arm shape
// (the URDF's and the gripper's), and every point sampled inside any of those solids is
// inside the converted shapes with no padding; points 5 cm beyond the hand's scoop are
// not.
TEST(TabletopArmShapesTest, CoversEveryShapeOfTheArmAndTheGripper) {
  const arm::RobotModel model = arm::RobotModel::LoadDefault();
  size_t num_shapes = arm::GripperSelfFilterShapes().size();
  for (const auto& b : model.bodies()) num_shapes += b.shapes.size();
  std::mt19937 rng(3);
  for (const arm::JointVector& q :
       {arm::JointVector(arm::JointVector::Zero()), arm::HomePosition(),
        arm::JointVector(
            (arm::JointVector() << 0.4, 0.7, -0.3, -1.2, 0.5, 1.0, -0.6).finished())}) {
    const perception::RobotShapes shapes = CalcArmRobotShapes(model, q);
    EXPECT_EQ(shapes.capsules.size() + shapes.boxes.size(), num_shapes);
    perception::SelfFilter filter(0.0);
    filter.set_shapes(shapes);
    arm::BodyPoses X;
    model.CalcBodyPoses(q, &X);
    std::vector<std::pair<arm::Shape, Eigen::Isometry3d>> solids;
    for (int b = 0; b < arm::kNumBodies; ++b)
      for (const arm::Shape& s : model.bodies()[b].shapes)
        solids.push_back({s, X[b] * s.X_body_shape});
    const Eigen::Isometry3d X_base_hand = X[arm::kNumBodies - 1] * model.X_7_hand();
    for (const arm::Shape& s : arm::GripperSelfFilterShapes())
      solids.push_back({s, X_base_hand * s.X_body_shape});
    for (const auto& [s, X_base_shape] : solids) {
      for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d p = SampleInside(s, X_base_shape, &rng);
        ASSERT_TRUE(filter.Contains(p)) << s.name << " at q " << q.transpose();
      }
    }
    // The open fingertips (14.45 cm along the approach {H} y, at the finger bases'
    // height) are removed; 5 cm beyond them, on the scoop's plane, nothing is.
    EXPECT_TRUE(filter.Contains(X_base_hand * Eigen::Vector3d(arm::GripperMidPlaneX() + 0.0335, 0.14, 0.097)));
    EXPECT_FALSE(filter.Contains(X_base_hand * Eigen::Vector3d(arm::GripperMidPlaneX(), 0.21, 0)));
  }
}

}  // namespace
}  // namespace ssg::segmenter
