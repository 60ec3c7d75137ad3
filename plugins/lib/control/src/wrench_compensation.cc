#include "ssg/control/wrench_compensation.h"

#include <stdexcept>
#include <string>

namespace ssg::control {

SensorMotion SensorMotion::FromJacobian(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jdot,
                                        const Eigen::VectorXd& qdot_radps,
                                        const Eigen::VectorXd& qddot_radps2) {
  const auto n = J.cols();
  if (J.rows() != 6 || Jdot.rows() != 6 || Jdot.cols() != n || qdot_radps.size() != n ||
      qddot_radps2.size() != n) {
    throw std::invalid_argument(
        "SensorMotion::FromJacobian: need J and Jdot 6 x n and q̇, q̈ of size n; got J " +
        std::to_string(J.rows()) + "x" + std::to_string(J.cols()) + ", Jdot " +
        std::to_string(Jdot.rows()) + "x" + std::to_string(Jdot.cols()) + ", q̇ " +
        std::to_string(qdot_radps.size()) + ", q̈ " + std::to_string(qddot_radps2.size()));
  }
  const Eigen::Matrix<double, 6, 1> v = J * qdot_radps;                        // eq. 3.3.7
  const Eigen::Matrix<double, 6, 1> a = Jdot * qdot_radps + J * qddot_radps2;  // eq. 3.3.6
  SensorMotion m;
  m.a_B_mps2 = a.head<3>();
  m.w_B_radps = v.tail<3>();
  m.wdot_B_radps2 = a.tail<3>();
  return m;
}

WrenchCompensator::WrenchCompensator(const ToolInertia& tool, const Eigen::Vector3d& g_B_mps2)
    : tool_(tool), g_B_(g_B_mps2) {
  if (!(tool.mass_kg >= 0.0)) {
    throw std::invalid_argument("WrenchCompensator: tool mass must be >= 0 kg, got " +
                                std::to_string(tool.mass_kg));
  }
}

Wrench6 WrenchCompensator::InertialWrench(const Eigen::Matrix3d& R_BS,
                                          const SensorMotion& motion) const {
  const Eigen::Matrix3d R_SB = R_BS.transpose();  // T_inv of eq. 3.3.8
  const Eigen::Vector3d a = R_SB * motion.a_B_mps2;
  const Eigen::Vector3d w = R_SB * motion.w_B_radps;
  const Eigen::Vector3d wd = R_SB * motion.wdot_B_radps2;
  const Eigen::Vector3d g = R_SB * g_B_;
  const Eigen::Vector3d& c = tool_.p_S_com_m;
  const Eigen::Matrix3d& I = tool_.I_com_S_kgm2;
  const Eigen::Vector3d a_c = a + wd.cross(c) + w.cross(w.cross(c));
  const Eigen::Vector3d f = tool_.mass_kg * (g - a_c);
  Wrench6 out;
  out.head<3>() = f;
  out.tail<3>() = c.cross(f) - (I * wd + w.cross(I * w));
  return out;
}

Wrench6 WrenchCompensator::ExternalWrench(const Wrench6& ft_sensor_S, const Eigen::Matrix3d& R_BS,
                                          const SensorMotion& motion) const {
  return ft_sensor_S - InertialWrench(R_BS, motion) - bias_;
}

BiasEstimator::BiasEstimator(const Params& params) : params_(params) {
  if (!(params.window_s > 0.0)) {
    throw std::invalid_argument("BiasEstimator: window_s must be > 0 s, got " +
                                std::to_string(params.window_s));
  }
}

void BiasEstimator::Reset() {
  samples_.clear();
  elapsed_s_ = 0.0;
  ready_ = false;
  bias_.setZero();
}

bool BiasEstimator::Add(double dt_s, const Wrench6& residual_S, const Eigen::Vector3d& v_B_mps,
                        const Eigen::Vector3d& w_B_radps) {
  const bool still = v_B_mps.norm() <= params_.max_linear_speed_mps &&
                     w_B_radps.norm() <= params_.max_angular_speed_radps;
  if (!still) {
    samples_.clear();
    elapsed_s_ = 0.0;
    return ready_;
  }
  samples_.push_back(residual_S);
  elapsed_s_ += samples_.size() > 1 ? dt_s : 0.0;
  Wrench6 lo = samples_.front(), hi = samples_.front();
  for (const auto& s : samples_) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  const Wrench6 spread = hi - lo;
  if (spread.head<3>().maxCoeff() > params_.max_force_spread_n ||
      spread.tail<3>().maxCoeff() > params_.max_torque_spread_nm) {
    // Not steady (a contact, a knock): start again from this sample.
    samples_.clear();
    samples_.push_back(residual_S);
    elapsed_s_ = 0.0;
    return ready_;
  }
  if (elapsed_s_ + 1e-12 >= params_.window_s) {
    Wrench6 sum = Wrench6::Zero();
    for (const auto& s : samples_) sum += s;
    bias_ = sum / static_cast<double>(samples_.size());
    ready_ = true;
    samples_.clear();
    elapsed_s_ = 0.0;
  }
  return ready_;
}

}  // namespace ssg::control
