#pragma once

#include <vector>

#include "ssg/arm/robot_model.h"

namespace ssg::arm {

struct TrajectoryPoint {
  double time_s = 0;
  JointVector q = JointVector::Zero();    ///< [rad]
  JointVector qd = JointVector::Zero();   ///< [rad/s]
  JointVector qdd = JointVector::Zero();  ///< [rad/s²]
};

/// Times a piecewise-linear joint path: each segment is a straight line followed with a
/// trapezoidal (or triangular) profile of its path parameter, the joints synchronised so
/// that the most constrained one just reaches its velocity or acceleration limit, at rest
/// at every waypoint. Waypoints are few after simplification, so the stops cost little;
/// a blended profile (TOPP-RA) would be faster and is future work. Samples every
/// `sample_period_s` plus every waypoint. Throws ArmError for non-positive limits or
/// period, or a non-finite waypoint.
std::vector<TrajectoryPoint> TimeParameterize(const std::vector<JointVector>& path,
                                              const JointVector& velocity_limits_radps,
                                              const JointVector& acceleration_limits_radps2,
                                              double sample_period_s);

}  // namespace ssg::arm
