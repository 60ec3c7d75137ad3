// Enum names of ssg/msgs.idl. The JSON printers and RegisterTypes are in msgs_json.cc,
// next to the printers they register (they are private to that file).

#include "ssg/msgs/types.h"

namespace ssg::msgs {

// No default in the switches: -Wswitch then flags an enumerator added to the IDL and
// not named here. Values outside the enum fall through to "UNKNOWN".

const char* ToString(ssg_msgs_GripperCommandType command) {
  switch (command) {
    case ssg_msgs_GRIPPER_OPEN:
      return "OPEN";
    case ssg_msgs_GRIPPER_CLOSE:
      return "CLOSE";
    case ssg_msgs_GRIPPER_HOLD:
      return "HOLD";
  }
  return "UNKNOWN";
}

const char* ToString(ssg_msgs_GripperState state) {
  switch (state) {
    case ssg_msgs_GRIPPER_FULL_EXTENDED:
      return "FULL_EXTENDED";
    case ssg_msgs_GRIPPER_FLEXING:
      return "FLEXING";
    case ssg_msgs_GRIPPER_CONTACT:
      return "CONTACT";
    case ssg_msgs_GRIPPER_READY_TO_BE_EXTENDED:
      return "READY_TO_BE_EXTENDED";
    case ssg_msgs_GRIPPER_FAULT:
      return "FAULT";
  }
  return "UNKNOWN";
}

const char* ToString(ssg_msgs_TaskState state) {
  switch (state) {
    case ssg_msgs_TASK_IDLE:
      return "IDLE";
    case ssg_msgs_TASK_DETECTING:
      return "DETECTING";
    case ssg_msgs_TASK_SELECTING:
      return "SELECTING";
    case ssg_msgs_TASK_PLANNING:
      return "PLANNING";
    case ssg_msgs_TASK_APPROACHING:
      return "APPROACHING";
    case ssg_msgs_TASK_SCOOPING:
      return "SCOOPING";
    case ssg_msgs_TASK_CLOSING:
      return "CLOSING";
    case ssg_msgs_TASK_LIFTING:
      return "LIFTING";
    case ssg_msgs_TASK_RETURNING:
      return "RETURNING";
    case ssg_msgs_TASK_SUCCEEDED:
      return "SUCCEEDED";
    case ssg_msgs_TASK_FAILED:
      return "FAILED";
  }
  return "UNKNOWN";
}

// --- Controller (ssg.controller.hybrid_force_velocity) ---

const char* ToString(ssg_msgs_ControllerPhase phase) {
  switch (phase) {
    case ssg_msgs_CONTROLLER_WAITING:
      return "WAITING";
    case ssg_msgs_CONTROLLER_IDLE:
      return "IDLE";
    case ssg_msgs_CONTROLLER_TRAJECTORY:
      return "TRAJECTORY";
    case ssg_msgs_CONTROLLER_HOLD:
      return "HOLD";
    case ssg_msgs_CONTROLLER_BIAS:
      return "BIAS";
    case ssg_msgs_CONTROLLER_DESCEND:
      return "DESCEND";
    case ssg_msgs_CONTROLLER_SLIDE:
      return "SLIDE";
    case ssg_msgs_CONTROLLER_POST_CONTACT_SLIDE:
      return "POST_CONTACT_SLIDE";
    case ssg_msgs_CONTROLLER_DONE:
      return "DONE";
    case ssg_msgs_CONTROLLER_FAILED:
      return "FAILED";
    case ssg_msgs_CONTROLLER_ABORTED:
      return "ABORTED";
  }
  return "UNKNOWN";
}

const char* ToString(ssg_msgs_ControllerCommandType command) {
  switch (command) {
    case ssg_msgs_CONTROLLER_CMD_HOLD:
      return "HOLD";
    case ssg_msgs_CONTROLLER_CMD_ABORT:
      return "ABORT";
    case ssg_msgs_CONTROLLER_CMD_RESET:
      return "RESET";
  }
  return "UNKNOWN";
}

}  // namespace ssg::msgs
