#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ssg/control/wrench_compensation.h"

namespace ssg::control {

/// The wrist F/T sensor's frame and what hangs below it, read from the arm's URDF.
struct SensorTool {
  /// The sensor frame S (the frame of the sensor link) in the flange frame.
  Eigen::Isometry3d X_flange_sensor = Eigen::Isometry3d::Identity();
  /// Mass, CoM and inertia of the links rigidly attached below the sensor link, in S.
  /// The sensor link itself is not part of it: its mass sits on the arm's side of the
  /// strain gauges (the simulator measures the same way: adapter + gripper).
  control::ToolInertia tool;
  /// The links summed into `tool`, in tree order.
  std::vector<std::string> links;
};

/// Finds `sensor_link` among the links rigidly attached (fixed joints) below
/// `flange_link` and sums the inertials of the links rigidly attached below it into one
/// rigid body (parallel-axis theorem). Throws std::invalid_argument naming the source
/// and the link when the URDF does not parse, a link is missing, or a non-fixed joint
/// hangs below the sensor (the compensation needs a rigid tool).
SensorTool ReadSensorTool(const std::string& urdf_xml, const std::string& source_name,
                          const std::string& flange_link, const std::string& sensor_link);

/// ReadSensorTool on the file at `path`. Throws std::invalid_argument if it cannot be read.
SensorTool ReadSensorToolFile(const std::string& path, const std::string& flange_link,
                              const std::string& sensor_link);

}  // namespace ssg::control
