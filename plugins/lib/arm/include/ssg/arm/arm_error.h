#pragma once

#include <stdexcept>
#include <string>

namespace ssg::arm {

/// Thrown for an input the arm library cannot use (a NaN, a wrong joint count, a joint
/// outside its limits, a missing or malformed URDF); the message names the value and
/// what is allowed.
class ArmError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace ssg::arm
