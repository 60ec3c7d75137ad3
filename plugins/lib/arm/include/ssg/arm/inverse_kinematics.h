#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "ssg/arm/robot_model.h"

namespace ssg::arm {

struct IkOptions {
  int max_iterations_per_seed = 150;
  int random_seeds = 12;  ///< tried after the given seeds
  uint32_t rng_seed = 1;  ///< for the random seeds, so a solve is reproducible
  double position_tolerance_m = 1e-5;
  double orientation_tolerance_rad = 1e-4;
  double damping = 0.05;      ///< λ of the damped least squares at a singularity
  double max_step_rad = 0.3;  ///< largest joint change per iteration
  double posture_gain = 0.2;  ///< null-space pull towards the preferred posture
  double limit_gain = 0.02;   ///< null-space push away from the joint limits
  /// Null-space-only iterations after convergence, improving the posture.
  int refine_iterations = 30;
  /// The posture the null space is pulled towards (thesis q_home by default).
  JointVector preferred = (JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();
  /// Optional acceptance test of a converged solution (e.g. collision-free); a refused
  /// solution counts as a failed seed and the next seed is tried.
  std::function<bool(const JointVector&)> accept;
};

struct IkResult {
  bool success = false;
  JointVector q = JointVector::Zero();
  int iterations = 0;  ///< summed over every seed tried
  int seeds_tried = 0;
  int converged_but_refused = 0;  ///< solutions that `accept` refused
  double position_error_m = 0;    ///< residual of the returned q
  double orientation_error_rad = 0;
};

/// Inverse kinematics of the frame X_7_tool (body 7) for the redundant arm: damped least
/// squares (Wampler 1986), damped only near singularities (Maciejewski & Klein 1988), with a
/// secondary task projected into the Jacobian's null space (Liégeois 1977) that pulls towards
/// IkOptions::preferred and away from the joint limits (Zghal et al. 1990's criterion), refined
/// after convergence; joints are clamped to their limits at every step. Restarts from each seed,
/// then from seeded random postures, until one converges and is accepted.
class InverseKinematics {
 public:
  InverseKinematics(const RobotModel& model, const Eigen::Isometry3d& X_7_tool);

  /// Throws ArmError for a non-finite target or seed.
  IkResult Solve(const Eigen::Isometry3d& X_base_target, const std::vector<JointVector>& seeds,
                 const IkOptions& options = {}) const;

  /// One seed, no restarts.
  IkResult SolveFrom(const Eigen::Isometry3d& X_base_target, const JointVector& seed,
                     const IkOptions& options) const;

 private:
  const RobotModel& model_;
  Eigen::Isometry3d X_7_tool_;
};

/// Rotation error as a vector (axis * angle) that takes R to R_target, in {base}.
Eigen::Vector3d OrientationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R);

}  // namespace ssg::arm
