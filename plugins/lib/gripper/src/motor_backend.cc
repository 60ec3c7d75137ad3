#include "ssg/gripper/motor_backend.h"

namespace ssg::gripper {

const char* ToString(Motor motor) {
  switch (motor) {
    case Motor::kFinger:
      return "finger";
    case Motor::kScoop:
      return "scoop";
  }
  return "unknown";
}

}  // namespace ssg::gripper
