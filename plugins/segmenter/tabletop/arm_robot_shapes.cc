#include "arm_robot_shapes.h"

#include "ssg/arm/gripper_geometry.h"

namespace ssg::segmenter {
namespace {

void Append(const arm::Shape& s, const Eigen::Isometry3d& X_base_shape,
            perception::RobotShapes* out) {
  // ssg::arm's cylinders and capsules lie along the shape frame's z, centred on it.
  const Eigen::Vector3d axis = X_base_shape.linear().col(2);
  const Eigen::Vector3d c = X_base_shape.translation();
  switch (s.type) {
    case arm::Shape::Type::kBox:
      out->boxes.push_back({X_base_shape, s.size_m / 2});
      break;
    case arm::Shape::Type::kSphere:
      out->capsules.push_back({c, c, s.size_m.x()});
      break;
    case arm::Shape::Type::kCapsule: {
      const double half = s.size_m.y() / 2;
      out->capsules.push_back({c - half * axis, c + half * axis, s.size_m.x()});
      break;
    }
    case arm::Shape::Type::kCylinder: {
      const double r = s.size_m.x();
      out->boxes.push_back({X_base_shape, Eigen::Vector3d(r, r, s.size_m.y() / 2)});
      break;
    }
  }
}

}  // namespace

perception::RobotShapes CalcArmRobotShapes(const arm::RobotModel& model,
                                           const arm::JointVector& q) {
  arm::BodyPoses X_base_body;
  model.CalcBodyPoses(q, &X_base_body);
  perception::RobotShapes out;
  for (int b = 0; b < arm::kNumBodies; ++b) {
    for (const arm::Shape& s : model.bodies()[b].shapes) {
      Append(s, X_base_body[b] * s.X_body_shape, &out);
    }
  }
  // The gripper is not in the URDF's collision geometry (ssg::arm's gripper_geometry is
  // its one source, given in {H}); the collision model adds GripperShapes() the same
  // way. The self-filter also removes the space the fingers can take.
  const Eigen::Isometry3d X_base_hand = X_base_body[arm::kNumBodies - 1] * model.X_7_hand();
  for (const arm::Shape& s : arm::GripperSelfFilterShapes()) {
    Append(s, X_base_hand * s.X_body_shape, &out);
  }
  return out;
}

}  // namespace ssg::segmenter
