#pragma once

#include <vector>

#include "ssg/arm/robot_model.h"

namespace ssg::arm {

/// The gripper's collision shapes in its frame {H} (origin on the palm face at the scoop
/// hinge, y along the approach, z normal to the scoop towards the fingers): the wrist box
/// behind the palm face and the scoop plate in front of it. This is the one place the
/// planner's gripper geometry comes from; the numbers are those of
/// ssg::hand::HandGeometry when the hand library is built, else Table 3.1's.
std::vector<Shape> GripperShapes();

/// The two open (straight) fingers in {H} at dovetail angles theta_left, theta_right
/// [rad]: one box per finger, as ssg::hand::HandModel places them (FingerRoot, the
/// dovetail's rotation). For the planner's collision model of the approach: without
/// them a path swept a C2 finger through a 5 cm bottle. Empty when the hand library is
/// not built.
std::vector<Shape> OpenFingerShapes(double theta_left_rad, double theta_right_rad);

/// GripperShapes() plus one box around the space the fingers can take in {H}, open or
/// closed, in any dovetail setting: for the self-filter of the segmenter, which must
/// not report the fingers (or what they hold) as objects. Not for collision checking:
/// the planner would see the fingers where they are not.
std::vector<Shape> GripperSelfFilterShapes();

/// [m] depth of the wrist behind the palm face, along -y of {H}: the URDF's
/// ssg_hand_joint must place {H} this far past the adapter (checked by a test).
double GripperWristDepth();
/// [m] x in {H} of the hand's centre plane (the fingers' mid-plane, docs/hand.md): the
/// wrist and the scoop are centred on it, and so is the flange axis.
double GripperMidPlaneX();
/// [m] length of the scoop plate along y of {H}, from the hinge ({H}'s origin) to its
/// edge.
double GripperScoopLength();

}  // namespace ssg::arm
