#pragma once

#include "ssg/arm/robot_model.h"
#include "ssg/perception/self_filter.h"

namespace ssg::segmenter {

/// The robot's collision geometry at joint vector q as the self-filter's primitives,
/// in {base}: every body's shapes from `model` (the URDF's capsules and cylinders) and
/// the gripper's shapes of ssg::arm::GripperSelfFilterShapes() on {H} (the wrist and
/// scoop the planner checks for collisions, and the fingers' space). Capsules and
/// boxes map one to one; a sphere becomes a
/// capsule of zero length; a cylinder becomes the box around it (the self-filter has no
/// cylinder, and for the short cylinders of the arm, link 7, the F/T sensor and the
/// adapter, a box is a tighter cover than the capsule, which would overshoot both ends
/// by the radius).
perception::RobotShapes CalcArmRobotShapes(const arm::RobotModel& model, const arm::JointVector& q);

}  // namespace ssg::segmenter
