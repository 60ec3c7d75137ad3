#include "ssg/control/wrench_compensation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace ssg::control {
namespace {

// A 0.55 kg hand (the MuJoCo note's) with its CoM 8 cm below the flange, 1 cm aside.
ToolInertia Hand() {
  ToolInertia t;
  t.mass_kg = 0.55;
  t.p_S_com_m = Eigen::Vector3d(0.01, 0.0, 0.08);
  t.I_com_S_kgm2 = Eigen::Vector3d(2e-3, 3e-3, 1e-3).asDiagonal();
  return t;
}

// What a perfect sensor reads for the hand at rest plus an external wrench: the tool's
// weight at its CoM (a load on the sensor) plus the external load, all in S.
Wrench6 StaticReading(const ToolInertia& t, const Eigen::Matrix3d& R_BS, const Eigen::Vector3d& g_B,
                      const Wrench6& ext_S) {
  const Eigen::Vector3d w_S = R_BS.transpose() * (t.mass_kg * g_B);
  Wrench6 r;
  r.head<3>() = w_S;
  r.tail<3>() = t.p_S_com_m.cross(w_S);
  return r + ext_S;
}

// Tests that eq. 3.3.5 returns a known external wrench at rest in several
// orientations of the sensor (hanging, tilted, sideways, upside down).
TEST(WrenchCompensatorTest, RecoversAStaticExternalWrenchInSeveralOrientations) {
  const ToolInertia hand = Hand();
  const Eigen::Vector3d g(0, 0, -9.81);
  const WrenchCompensator comp(hand, g);
  Wrench6 ext;
  ext << 0.3, -0.2, 1.0, 0.01, -0.02, 0.005;
  const Eigen::Matrix3d orientations[] = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(),
      (Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()))
          .toRotationMatrix()};
  for (const auto& R : orientations) {
    const Wrench6 reading = StaticReading(hand, R, g, ext);
    const Wrench6 got = comp.ExternalWrench(reading, R, SensorMotion{});
    EXPECT_LT((got - ext).norm(), 1e-12) << got.transpose();
    // And the model is not a no-op: the weight is 5.4 N and must have been removed.
    EXPECT_NEAR(comp.InertialWrench(R, SensorMotion{}).head<3>().norm(), 0.55 * 9.81, 1e-12);
  }
}

// Tests the inertial part for known motions at the hanging pose: an upward
// acceleration of 2 m/s^2 adds m*a to the weight's pull; a spin about z with the CoM
// 1 cm off the axis pulls the sensor outward by m w^2 r; an angular acceleration adds
// m (wdot x c) and the reaction I_c wdot.
TEST(WrenchCompensatorTest, InertialWrenchOfAKnownAcceleration) {
  const ToolInertia hand = Hand();
  const WrenchCompensator comp(hand);
  SensorMotion up;
  up.a_B_mps2 = Eigen::Vector3d(0, 0, 2.0);
  const Wrench6 w = comp.InertialWrench(Eigen::Matrix3d::Identity(), up);
  EXPECT_NEAR(w[2], -0.55 * (9.81 + 2.0), 1e-12);  // pulled down harder
  EXPECT_NEAR(w[0], 0.0, 1e-12);

  SensorMotion spin;
  spin.w_B_radps = Eigen::Vector3d(0, 0, 3.0);
  const Wrench6 s = comp.InertialWrench(Eigen::Matrix3d::Identity(), spin);
  EXPECT_NEAR(s[0], 0.55 * 9.0 * 0.01, 1e-12);  // m w^2 r, along +x where the CoM is
  EXPECT_NEAR(s[2], -0.55 * 9.81, 1e-12);

  SensorMotion twist;  // angular acceleration about x: the tool's I_c wdot and m a_c at c
  twist.wdot_B_radps2 = Eigen::Vector3d(5.0, 0, 0);
  const Wrench6 t = comp.InertialWrench(Eigen::Matrix3d::Identity(), twist);
  // a_c = wdot x c = (5,0,0) x (0.01,0,0.08) = (0,-0.4,0); f = m(g - a_c).
  EXPECT_NEAR(t[1], 0.55 * 0.4, 1e-12);
  const Eigen::Vector3d f = t.head<3>();
  const Eigen::Vector3d tau = hand.p_S_com_m.cross(f) - Eigen::Vector3d(2e-3 * 5.0, 0, 0);
  EXPECT_LT((t.tail<3>() - tau).norm(), 1e-12);
}

// Tests eqs. 3.3.6-3.3.7 from a Jacobian: a 2-joint planar example.
TEST(SensorMotionTest, FromJacobianIsJdotQdotPlusJQddot) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 2), Jd = Eigen::MatrixXd::Zero(6, 2);
  J(0, 0) = 1.0;  // joint 0 moves along x
  J(5, 1) = 1.0;  // joint 1 turns about z
  Jd(1, 0) = 0.5;
  const SensorMotion m =
      SensorMotion::FromJacobian(J, Jd, Eigen::Vector2d(2.0, 0.3), Eigen::Vector2d(0.1, -0.2));
  EXPECT_NEAR(m.a_B_mps2.x(), 0.1, 1e-12);
  EXPECT_NEAR(m.a_B_mps2.y(), 1.0, 1e-12);
  EXPECT_NEAR(m.w_B_radps.z(), 0.3, 1e-12);
  EXPECT_NEAR(m.wdot_B_radps2.z(), -0.2, 1e-12);
  EXPECT_THROW(SensorMotion::FromJacobian(J, Jd, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

// Tests the bias estimate: the mean of a noisy still window; motion restarts it.
TEST(BiasEstimatorTest, AveragesAStillWindowAndRestartsOnMotion) {
  BiasEstimator::Params p;
  p.window_s = 0.5;
  BiasEstimator est(p);
  Wrench6 bias;
  bias << 0.4, -0.3, 0.2, 0.01, 0.02, -0.01;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  const double dt = 0.001;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // 0.3 s still, then a motion: not ready, window restarted.
  for (int i = 0; i < 300; ++i) EXPECT_FALSE(est.Add(dt, bias, zero, zero));
  EXPECT_FALSE(est.Add(dt, bias, Eigen::Vector3d(0.05, 0, 0), zero));
  int samples = 0;
  bool ready = false;
  while (!ready) {
    Wrench6 s = bias;
    for (int k = 0; k < 3; ++k) s[k] += noise(rng);
    ready = est.Add(dt, s, zero, zero);
    ++samples;
    ASSERT_LT(samples, 1000);
  }
  EXPECT_EQ(samples, 501);  // 0.5 s of intervals
  // Mean of ~500 samples of 0.1 N noise: standard error 0.0045 N.
  EXPECT_LT((est.bias() - bias).head<3>().cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((est.bias() - bias).tail<3>().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BiasEstimatorTest, AContactTransientRestartsTheWindow) {
  BiasEstimator est(BiasEstimator::Params{});
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Wrench6 s = Wrench6::Zero();
  for (int i = 0; i < 400; ++i) est.Add(0.001, s, zero, zero);
  s[2] = 2.0;  // a knock: 2 N
  est.Add(0.001, s, zero, zero);
  s[2] = 0.0;
  bool ready = false;
  int n = 0;
  while (!ready && n < 2000) {
    ready = est.Add(0.001, s, zero, zero);
    ++n;
  }
  EXPECT_GE(n, 500);  // the 400 samples before the knock were discarded
  EXPECT_NEAR(est.bias()[2], 0.0, 1e-12);
}

}  // namespace
}  // namespace ssg::control
