#pragma once

#include <Eigen/Core>

#include "ssg/control/types.h"

namespace ssg::control {

/// Twist -> joint velocities by damped least squares on a given Jacobian (issue 7:
/// "damped, joint limits respected"):
///   q̇ = J^T (J J^T + lambda^2 I)^-1 xi,
/// with lambda raised near singularities (Nakamura & Hanafusa 1986: lambda^2 =
/// (1 - (sigma_min / epsilon)^2) lambda_max^2 when sigma_min < epsilon).
/// Joint position limits: a joint that would cross its limit (minus a margin) within
/// one period is frozen (its column removed) and the rest re-solved, so the remaining
/// joints take over the task where they can. Velocity limits: the whole q̇ is scaled
/// down uniformly, which keeps the direction of the twist (the force axis stays the
/// force axis).
class DampedLeastSquares {
 public:
  struct Params {
    double lambda_max = 0.05;  // mixed units, as J
    double epsilon = 0.05;
    double position_margin_rad = 0.02;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("dls_lambda_max", &lambda_max,
               {"", 0.0, 1.0, "damping of the least squares at a singularity"});
      a->Visit("dls_epsilon", &epsilon,
               {"", 1e-4, 1.0, "smallest singular value below which the damping starts"});
      a->Visit("joint_limit_margin_rad", &position_margin_rad,
               {"rad", 0.0, 0.5,
                "a joint stops this far inside its position limits in Cartesian control"});
    }
  };

  struct Limits {
    Eigen::VectorXd q_min_rad;
    Eigen::VectorXd q_max_rad;
    Eigen::VectorXd qdot_max_radps;  ///< > 0
  };

  struct Result {
    Eigen::VectorXd qdot_radps;
    double scale = 1.0;  ///< uniform velocity-limit scaling applied (<= 1)
    Eigen::Matrix<bool, Eigen::Dynamic, 1> frozen;  ///< joints held at their position limit
    Twist6 achieved_twist = Twist6::Zero();         ///< J q̇
  };

  /// Throws std::invalid_argument if the limits' sizes differ or q_min > q_max or a
  /// velocity limit is not > 0.
  DampedLeastSquares(const Params& params, Limits limits);

  /// `J` is 6 x n ([linear; angular] rows), `q` the joint positions, `dt_s` the
  /// period the result will be applied for.
  Result Solve(const Eigen::MatrixXd& J, const Twist6& twist, const Eigen::VectorXd& q_rad,
               double dt_s) const;
  const Limits& limits() const { return limits_; }

 private:
  Params params_;
  Limits limits_;
};

}  // namespace ssg::control
