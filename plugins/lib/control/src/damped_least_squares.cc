#include "ssg/control/damped_least_squares.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssg::control {

DampedLeastSquares::DampedLeastSquares(const Params& params, Limits limits)
    : params_(params), limits_(std::move(limits)) {
  const auto n = limits_.q_min_rad.size();
  if (limits_.q_max_rad.size() != n || limits_.qdot_max_radps.size() != n || n == 0) {
    throw std::invalid_argument(
        "DampedLeastSquares: q_min, q_max and qdot_max need the same, "
        "non-zero size");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(limits_.q_min_rad[i] <= limits_.q_max_rad[i]) || !(limits_.qdot_max_radps[i] > 0)) {
      throw std::invalid_argument("DampedLeastSquares: joint " + std::to_string(i) +
                                  " needs q_min <= q_max and qdot_max > 0");
    }
  }
}

DampedLeastSquares::Result DampedLeastSquares::Solve(const Eigen::MatrixXd& J, const Twist6& twist,
                                                     const Eigen::VectorXd& q_rad,
                                                     double dt_s) const {
  const auto n = limits_.q_min_rad.size();
  if (J.rows() != 6 || J.cols() != n || q_rad.size() != n || !(dt_s > 0)) {
    throw std::invalid_argument("DampedLeastSquares::Solve: need J 6 x " + std::to_string(n) +
                                ", q of size " + std::to_string(n) + " and dt > 0; got J " +
                                std::to_string(J.rows()) + "x" + std::to_string(J.cols()) + ", q " +
                                std::to_string(q_rad.size()));
  }
  Result r;
  r.frozen = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, false);
  r.qdot_radps = Eigen::VectorXd::Zero(n);
  // At most n passes: each pass freezes at least one more joint or ends.
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    Eigen::MatrixXd Jf = J;
    for (Eigen::Index i = 0; i < n; ++i)
      if (r.frozen[i]) Jf.col(i).setZero();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jf);
    const double sigma_min = svd.singularValues().minCoeff();
    double lambda2 = 0.0;
    if (sigma_min < params_.epsilon) {
      const double s = sigma_min / params_.epsilon;
      lambda2 = (1.0 - s * s) * params_.lambda_max * params_.lambda_max;
    }
    const Eigen::Matrix<double, 6, 6> A =
        Jf * Jf.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    r.qdot_radps = Jf.transpose() * A.ldlt().solve(twist);
    bool newly_frozen = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (r.frozen[i]) continue;
      const double next = q_rad[i] + r.qdot_radps[i] * dt_s;
      const bool low =
          next < limits_.q_min_rad[i] + params_.position_margin_rad && r.qdot_radps[i] < 0;
      const bool high =
          next > limits_.q_max_rad[i] - params_.position_margin_rad && r.qdot_radps[i] > 0;
      if (low || high) {
        r.frozen[i] = true;
        newly_frozen = true;
      }
    }
    if (!newly_frozen) break;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (r.frozen[i]) r.qdot_radps[i] = 0.0;
  double worst = 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(r.qdot_radps[i]) / limits_.qdot_max_radps[i]);
  r.scale = 1.0 / worst;
  r.qdot_radps *= r.scale;
  r.achieved_twist = J * r.qdot_radps;
  return r;
}

}  // namespace ssg::control
