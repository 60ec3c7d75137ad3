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

/// An optional bound on the linear speed of the hand frame {H}'s origin.
struct HandSpeedLimit {
  const RobotModel* model = nullptr;  ///< forward kinematics of {H}; null = no bound
  double max_mps = 0;                 ///< [m/s], > 0
};

/// Times a piecewise-linear joint path: each segment is a straight line followed with a
/// trapezoidal (or triangular) profile of its path parameter, the joints synchronised so
/// that the most constrained one just reaches its velocity or acceleration limit, at rest
/// at every waypoint. Waypoints are few after simplification, so the stops cost little;
/// a blended profile (TOPP-RA) would be faster and is future work. Samples every
/// `sample_period_s` plus every waypoint. With `hand_speed.model`, each segment's path
/// speed is also capped so that {H}'s origin moves at most `hand_speed.max_mps` (its
/// largest |dp/ds| over 32 points of the segment, by forward kinematics: within 1 % of
/// the bound for segments under ~1 rad, tested). Throws ArmError for non-positive limits
/// or period, or a non-finite waypoint.
std::vector<TrajectoryPoint> TimeParameterize(const std::vector<JointVector>& path,
                                              const JointVector& velocity_limits_radps,
                                              const JointVector& acceleration_limits_radps2,
                                              double sample_period_s,
                                              const HandSpeedLimit& hand_speed = {});

/// [m/s] the largest linear speed of {H}'s origin at the samples of `trajectory`
/// (J(q) q̇ by forward kinematics).
double PeakHandSpeed(const RobotModel& model, const std::vector<TrajectoryPoint>& trajectory);

}  // namespace ssg::arm
