#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>

#include "ssg/control/types.h"

namespace ssg::control {

/// Mass properties of what hangs below the F/T sensor (adapter + Soft ScoopGripper),
/// expressed in the sensor frame S.
struct ToolInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d p_S_com_m = Eigen::Vector3d::Zero();     ///< [m] CoM in S
  Eigen::Matrix3d I_com_S_kgm2 = Eigen::Matrix3d::Zero();  ///< [kg*m^2] about the CoM, in S
};

/// Motion of the sensor frame's origin, all in the base frame B.
struct SensorMotion {
  Eigen::Vector3d a_B_mps2 =
      Eigen::Vector3d::Zero();  ///< [m/s^2] linear acceleration, gravity NOT included
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();      ///< [rad/s] angular velocity
  Eigen::Vector3d wdot_B_radps2 = Eigen::Vector3d::Zero();  ///< [rad/s^2] angular acceleration

  /// Eqs. 3.3.6-3.3.7 without the gravity term (passed separately to the compensator):
  /// v = J q̇, a = J̇ q̇ + J q̈. `J` and `Jdot` are the 6 x n geometric Jacobian of the
  /// sensor origin in B, rows [linear; angular], and its time derivative (so the
  /// linear rows give the classical acceleration of the point). Throws
  /// std::invalid_argument on mismatched sizes.
  static SensorMotion FromJacobian(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jdot,
                                   const Eigen::VectorXd& qdot_radps,
                                   const Eigen::VectorXd& qddot_radps2);
};

/// ft_ext = ft_sensor - ft_inertial - bias, thesis eqs. 3.3.5-3.3.8.
///
/// Sign convention of the sensor reading: the wrench the tool exerts ON the sensor,
/// about the sensor origin, in S. A tool at rest then reads its own weight pointing
/// down, and a table pushing the scoop up reads as an upward force; this makes eq.
/// 3.3.5 a plain subtraction. A simulator or driver reporting the opposite sign negates
/// its reading before it gets here.
///
/// ft_inertial is the full Newton-Euler load of a rigid tool with its CoM at c:
///   a_c   = a + wdot x c + w x (w x c)             (all in S)
///   f_in  = m (g - a_c)
///   tau_in = c x f_in - (I_c wdot + w x I_c w)
/// Eq. 3.3.8 (inertia_tool (T^-1 a_ee) + (T^-1 v_ee) x inertia_tool (T^-1 v_ee), with
/// a_ee including +9.8 m/s^2 on z) is the same law written with a 6x6 spatial inertia;
/// here the CoM offset, which produces the weight's torque on the sensor, is explicit.
class WrenchCompensator {
 public:
  explicit WrenchCompensator(const ToolInertia& tool,
                             const Eigen::Vector3d& g_B_mps2 = Eigen::Vector3d(0, 0, -9.81));

  /// The tool's gravity and inertia load on the sensor, in S. `R_BS` is the sensor's
  /// orientation in the base frame (from forward kinematics).
  Wrench6 InertialWrench(const Eigen::Matrix3d& R_BS, const SensorMotion& motion) const;

  /// Eq. 3.3.5 with the bias removed: the external wrench, in S.
  Wrench6 ExternalWrench(const Wrench6& ft_sensor_S, const Eigen::Matrix3d& R_BS,
                         const SensorMotion& motion) const;

  /// The offset subtracted after the model (the sensor's bias), in S.
  const Wrench6& bias() const { return bias_; }
  void set_bias(const Wrench6& bias) { bias_ = bias; }
  const ToolInertia& tool() const { return tool_; }

 private:
  ToolInertia tool_;
  Eigen::Vector3d g_B_;
  Wrench6 bias_ = Wrench6::Zero();
};

/// Estimates the sensor bias at rest (section 3.3.3, "the sensor bias removed at
/// rest"): the mean of ft_sensor - ft_inertial over a window during which the arm is
/// still and the reading steady. Any sample that breaks stillness restarts the window,
/// so a bias is never averaged over motion or a contact transient.
class BiasEstimator {
 public:
  struct Params {
    double window_s = 0.5;  // MuJoCo facts note: tare after ~0.5 s at rest
    double max_linear_speed_mps = 1e-3;
    double max_angular_speed_radps = 1e-2;
    double max_force_spread_n = 1.0;  // 0.1 N of sensor noise spans ~0.7 N over a window
    double max_torque_spread_nm = 0.05;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("window_s", &window_s, {"s", 0.01, 10.0, "F/T bias averaging window at rest"});
      a->Visit("max_speed_mps", &max_linear_speed_mps,
               {"m/s", 1e-6, 1.0, "at rest: sensor origin slower than this"});
      a->Visit("max_angular_speed_radps", &max_angular_speed_radps,
               {"rad/s", 1e-5, 10.0, "at rest: sensor turning slower than this"});
      a->Visit("max_force_spread_n", &max_force_spread_n,
               {"N", 1e-3, 20.0, "steady: spread of each force component over the window"});
      a->Visit("max_torque_spread_nm", &max_torque_spread_nm,
               {"N*m", 1e-4, 5.0, "steady: spread of each torque component over the window"});
    }
  };

  explicit BiasEstimator(const Params& params);

  /// Adds one sample of ft_sensor - ft_inertial taken `dt_s` after the previous one,
  /// with the sensor's current velocity (B frame). Returns true when the window is
  /// complete: bias() is then valid.
  bool Add(double dt_s, const Wrench6& residual_S, const Eigen::Vector3d& v_B_mps,
           const Eigen::Vector3d& w_B_radps);
  bool ready() const { return ready_; }
  /// Mean of the last complete window; zero until ready().
  const Wrench6& bias() const { return bias_; }
  void Reset();

 private:
  Params params_;
  std::deque<Wrench6> samples_;
  double elapsed_s_ = 0.0;
  bool ready_ = false;
  Wrench6 bias_ = Wrench6::Zero();
};

}  // namespace ssg::control
