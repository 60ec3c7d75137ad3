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

}  // namespace ssg::msgs
