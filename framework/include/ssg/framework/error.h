#pragma once

#include <stdexcept>
#include <string>

namespace ssg {

/// Base of every error the framework throws. The message says what failed, on which
/// input, and what would fix it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plugin library could not be loaded, or an id could not be resolved.
class PluginError : public Error {
 public:
  using Error::Error;
};

/// A parameter value is missing, of the wrong type or out of range.
class ParameterError : public Error {
 public:
  using Error::Error;
};

/// A deployment file is malformed or inconsistent.
class DeploymentError : public Error {
 public:
  using Error::Error;
};

/// A Cyclone DDS call failed.
class DdsError : public Error {
 public:
  using Error::Error;
};

}  // namespace ssg
