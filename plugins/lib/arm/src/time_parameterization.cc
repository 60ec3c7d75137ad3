#include "ssg/arm/time_parameterization.h"

#include <cmath>

#include "ssg/arm/arm_error.h"

namespace ssg::arm {
namespace {

// Rest-to-rest profile of s in [0, 1] with |ṡ| <= v, |s̈| <= a.
struct Profile {
  double v, a, t_acc, t_total;
  void At(double t, double* s, double* sd, double* sdd) const {
    const double t_dec = t_total - t_acc;
    if (t < t_acc) {
      *s = 0.5 * a * t * t;
      *sd = a * t;
      *sdd = a;
    } else if (t < t_dec) {
      *s = 0.5 * a * t_acc * t_acc + v * (t - t_acc);
      *sd = v;
      *sdd = 0;
    } else {
      const double r = std::max(0.0, t_total - t);
      *s = 1.0 - 0.5 * a * r * r;
      *sd = a * r;
      *sdd = r > 0 ? -a : 0;
    }
  }
};

Profile MakeProfile(double v_max, double a_max) {
  Profile p{v_max, a_max, 0, 0};
  if (v_max * v_max / a_max >= 1.0) {  // never reaches v_max: triangle
    p.t_acc = std::sqrt(1.0 / a_max);
    p.v = a_max * p.t_acc;
    p.t_total = 2 * p.t_acc;
  } else {
    p.t_acc = v_max / a_max;
    p.t_total = 2 * p.t_acc + (1.0 - v_max * v_max / a_max) / v_max;
  }
  return p;
}

// [m] per unit of path parameter: {H}'s origin's largest |dp/ds| along q0 + s d, s in
// [0, 1] (central differences of the forward kinematics at 32 points).
double HandPathGain(const RobotModel& model, const JointVector& q0, const JointVector& d) {
  constexpr int kPoints = 32;
  constexpr double kH = 1e-4;
  double gain = 0;
  for (int k = 0; k < kPoints; ++k) {
    const double s = (k + 0.5) / kPoints;
    const Eigen::Vector3d a = model.CalcHandPose(q0 + d * (s - kH)).translation();
    const Eigen::Vector3d b = model.CalcHandPose(q0 + d * (s + kH)).translation();
    gain = std::max(gain, (b - a).norm() / (2 * kH));
  }
  return gain;
}

}  // namespace

double PeakHandSpeed(const RobotModel& model, const std::vector<TrajectoryPoint>& trajectory) {
  constexpr double kH = 1e-4;  // [s]
  double peak = 0;
  for (const auto& p : trajectory) {
    const Eigen::Vector3d a = model.CalcHandPose(p.q - p.qd * kH).translation();
    const Eigen::Vector3d b = model.CalcHandPose(p.q + p.qd * kH).translation();
    peak = std::max(peak, (b - a).norm() / (2 * kH));
  }
  return peak;
}

std::vector<TrajectoryPoint> TimeParameterize(const std::vector<JointVector>& path,
                                              const JointVector& v_lim, const JointVector& a_lim,
                                              double dt, const HandSpeedLimit& hand_speed) {
  if (!(dt > 0)) throw ArmError("time parameterization: sample period must be > 0 s");
  if (hand_speed.model != nullptr && !(hand_speed.max_mps > 0 && std::isfinite(hand_speed.max_mps)))
    throw ArmError("time parameterization: the hand speed limit must be finite and > 0 m/s");
  if (!((v_lim.array() > 0).all() && v_lim.allFinite() && (a_lim.array() > 0).all() &&
        a_lim.allFinite()))
    throw ArmError(
        "time parameterization: velocity and acceleration limits must be finite and > 0");
  std::vector<TrajectoryPoint> out;
  if (path.empty()) return out;
  for (const auto& q : path)
    if (!q.allFinite()) throw ArmError("time parameterization: a waypoint is not finite");
  TrajectoryPoint first;
  first.q = path.front();
  out.push_back(first);
  double t0 = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const JointVector d = path[i] - path[i - 1];
    if (d.cwiseAbs().maxCoeff() < 1e-12) continue;
    double v = INFINITY, a = INFINITY;
    for (int j = 0; j < kNumJoints; ++j) {
      if (std::abs(d[j]) < 1e-12) continue;
      v = std::min(v, v_lim[j] / std::abs(d[j]));
      a = std::min(a, a_lim[j] / std::abs(d[j]));
    }
    if (hand_speed.model != nullptr) {
      const double gain = HandPathGain(*hand_speed.model, path[i - 1], d);
      if (gain > 0) v = std::min(v, hand_speed.max_mps / gain);
    }
    const Profile p = MakeProfile(v, a);
    const int n = std::max(1, static_cast<int>(std::ceil(p.t_total / dt)));
    for (int k = 1; k <= n; ++k) {
      const double t = k == n ? p.t_total : k * dt;
      double s, sd, sdd;
      p.At(t, &s, &sd, &sdd);
      TrajectoryPoint pt;
      pt.time_s = t0 + t;
      pt.q = path[i - 1] + d * s;
      pt.qd = d * sd;
      pt.qdd = d * sdd;
      out.push_back(pt);
    }
    out.back().q = path[i];
    t0 += p.t_total;
  }
  return out;
}

}  // namespace ssg::arm
