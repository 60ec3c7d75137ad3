#pragma once

// C++ names for the message set of ssg/msgs.idl. The types themselves are the C
// structs idlc generates (Cyclone has no C++ binding on Debian); these aliases only
// spare code the ssg_msgs_ prefix and bind each topic type to its descriptor.

#include "ssg/framework/dds.h"
#include "ssg/framework/type_registry.h"
#include "ssg/msgs.h"

// Topic types: every @appendable top-level struct. The plain structs (Vector3, Pose,
// ...) are only meant to be nested (they are final, so they cannot grow), hence no
// traits: no port can be declared on them.
SSG_DDS_MESSAGE(ssg_msgs_PoseStamped);
SSG_DDS_MESSAGE(ssg_msgs_PointCloud);
SSG_DDS_MESSAGE(ssg_msgs_DetectedObjects);
SSG_DDS_MESSAGE(ssg_msgs_GraspConfiguration);
SSG_DDS_MESSAGE(ssg_msgs_JointState);
SSG_DDS_MESSAGE(ssg_msgs_JointTrajectory);
SSG_DDS_MESSAGE(ssg_msgs_Wrench);
SSG_DDS_MESSAGE(ssg_msgs_Twist);
SSG_DDS_MESSAGE(ssg_msgs_GripperCommand);
SSG_DDS_MESSAGE(ssg_msgs_GripperMotorStatus);
SSG_DDS_MESSAGE(ssg_msgs_TaskStatus);
SSG_DDS_MESSAGE(ssg_msgs_ServoCommand);
SSG_DDS_MESSAGE(ssg_msgs_ServoStatus);
SSG_DDS_MESSAGE(ssg_msgs_ObjectStates);
// Controller (ssg.controller.hybrid_force_velocity).
SSG_DDS_MESSAGE(ssg_msgs_ControllerCommand);
SSG_DDS_MESSAGE(ssg_msgs_ControllerStatus);
// Task (ssg.task.scoop_grasp).
SSG_DDS_MESSAGE(ssg_msgs_TaskOutcome);

namespace ssg::msgs {

// Nested structs.
using Vector3 = ssg_msgs_Vector3;
using Quaternion = ssg_msgs_Quaternion;
using Pose = ssg_msgs_Pose;
using OrientedBox = ssg_msgs_OrientedBox;
using JointTrajectoryPoint = ssg_msgs_JointTrajectoryPoint;
using ObjectState = ssg_msgs_ObjectState;

// Topic types.
using PoseStamped = ssg_msgs_PoseStamped;
using PointCloud = ssg_msgs_PointCloud;
using DetectedObjects = ssg_msgs_DetectedObjects;
using GraspConfiguration = ssg_msgs_GraspConfiguration;
using JointState = ssg_msgs_JointState;
using JointTrajectory = ssg_msgs_JointTrajectory;
using Wrench = ssg_msgs_Wrench;
using Twist = ssg_msgs_Twist;
using GripperCommand = ssg_msgs_GripperCommand;
using GripperMotorStatus = ssg_msgs_GripperMotorStatus;
using TaskStatus = ssg_msgs_TaskStatus;
using ServoCommand = ssg_msgs_ServoCommand;
using ServoStatus = ssg_msgs_ServoStatus;
using ObjectStates = ssg_msgs_ObjectStates;
// Controller.
using ControllerCommand = ssg_msgs_ControllerCommand;
using ControllerStatus = ssg_msgs_ControllerStatus;
// Task.
using TaskOutcome = ssg_msgs_TaskOutcome;

// Enums. The enumerators stay C names (ssg_msgs_GRIPPER_OPEN): an alias cannot
// rename them.
using GripperCommandType = ssg_msgs_GripperCommandType;
using GripperState = ssg_msgs_GripperState;
using TaskState = ssg_msgs_TaskState;
// Controller.
using ControllerPhase = ssg_msgs_ControllerPhase;
using ControllerCommandType = ssg_msgs_ControllerCommandType;

/// Adds every topic type of ssg/msgs.idl, with its JSON printer, to `registry`
/// (usually TypeRegistry::Global()). Calling it more than once is harmless.
void RegisterTypes(ssg::TypeRegistry& registry);

/// The enumerator's name without the enum's prefix: "OPEN", "FULL_EXTENDED",
/// "SCOOPING". "UNKNOWN" for a value outside the enum (a newer writer's enumerator).
const char* ToString(ssg_msgs_GripperCommandType command);
const char* ToString(ssg_msgs_GripperState state);
const char* ToString(ssg_msgs_TaskState state);
// Controller: "DESCEND", "ABORTED"...; "HOLD", "ABORT", "RESET".
const char* ToString(ssg_msgs_ControllerPhase phase);
const char* ToString(ssg_msgs_ControllerCommandType command);

}  // namespace ssg::msgs
