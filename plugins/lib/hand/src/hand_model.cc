#include "ssg/hand/hand_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ssg::hand {

double HandGeometry::FingerLength() const {
  return rigid_modules * rigid_length_m + (rigid_modules - 1) * flex_length_m;
}

namespace {

void RequirePositive(const char* name, double v, const char* unit) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream os;
    os << "hand geometry: " << name << " = " << v << " " << unit
       << " is not allowed; it must be a finite number > 0";
    throw HandError(os.str());
  }
}

void RequireRange(const char* name, double v, double lo, double hi, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "hand geometry: " << name << " = " << v << " " << unit
       << " is not allowed; it must be in [" << lo << ", " << hi << "] " << unit;
    throw HandError(os.str());
  }
}

}  // namespace

void HandGeometry::Validate() const {
  RequirePositive("wrist_width_m", wrist_width_m, "m");
  RequirePositive("wrist_height_m", wrist_height_m, "m");
  RequirePositive("wrist_depth_m", wrist_depth_m, "m");
  RequirePositive("finger_width_m", finger_width_m, "m");
  if (rigid_modules < 2 || rigid_modules > 10) {
    throw HandError("hand geometry: rigid_modules = " + std::to_string(rigid_modules) +
                    " is not allowed; it must be in [2, 10]");
  }
  RequirePositive("rigid_length_m", rigid_length_m, "m");
  RequirePositive("rigid_height_m", rigid_height_m, "m");
  RequirePositive("flex_length_m", flex_length_m, "m");
  RequirePositive("flex_height_m", flex_height_m, "m");
  RequirePositive("scoop_width_m", scoop_width_m, "m");
  RequirePositive("scoop_length_m", scoop_length_m, "m");
  RequireRange("mid_plane_x_m", mid_plane_x_m, -wrist_width_m, wrist_width_m, "m");
  RequirePositive("finger_spacing_m", finger_spacing_m, "m");
  RequireRange("finger_base_y_m", finger_base_y_m, -wrist_depth_m, scoop_length_m, "m");
  RequirePositive("finger_base_z_m", finger_base_z_m, "m");
  RequireRange("flex_max_bend_rad", flex_max_bend_rad, 0.0, M_PI, "rad");
  RequireRange("scoop_max_lift_rad", scoop_max_lift_rad, 0.0, M_PI / 2, "rad");
  RequireRange("finger_closure_share", finger_closure_share, 0.05, 0.95, "");
}

HandModel::HandModel(HandGeometry geometry) : geometry_(geometry) { geometry_.Validate(); }

Eigen::Vector3d HandModel::FingerBase(Side side) const {
  const double half = 0.5 * geometry_.finger_spacing_m;
  const double x = geometry_.mid_plane_x_m + (side == Side::kLeft ? -half : half);
  return {x, geometry_.finger_base_y_m, geometry_.finger_base_z_m};
}

Eigen::Vector3d HandModel::BendDirection(double theta_rad) {
  return {std::sin(theta_rad), 0.0, -std::cos(theta_rad)};
}

FingerPose HandModel::Finger(Side side, double theta_rad, double progress) const {
  const HandGeometry& g = geometry_;
  const Eigen::Vector3d e(0.0, 1.0, 0.0);
  const Eigen::Vector3d n = BendDirection(theta_rad);
  const double beta = std::clamp(progress, 0.0, 1.0) * g.flex_max_bend_rad;
  FingerPose pose;
  pose.nodes_m.reserve(2 * g.rigid_modules);
  pose.phalanx_centres_m.reserve(g.rigid_modules);
  Eigen::Vector3d p = FingerBase(side);
  pose.nodes_m.push_back(p);
  double phi = 0.0;  // tangent angle from e towards n
  for (int k = 0; k < g.rigid_modules; ++k) {
    const Eigen::Vector3d t = std::cos(phi) * e + std::sin(phi) * n;
    pose.phalanx_centres_m.push_back(p + 0.5 * g.rigid_length_m * t);
    p += g.rigid_length_m * t;
    pose.nodes_m.push_back(p);
    if (k + 1 == g.rigid_modules) break;
    // A flexible module bends with constant curvature (equal tendon tension along it).
    if (std::abs(beta) < 1e-12) {
      p += g.flex_length_m * t;
    } else {
      const double rho = g.flex_length_m / beta;
      p += rho * ((std::sin(phi + beta) - std::sin(phi)) * e +
                  (std::cos(phi) - std::cos(phi + beta)) * n);
    }
    phi += beta;
    pose.nodes_m.push_back(p);
  }
  pose.tip_m = p;
  return pose;
}

std::vector<Eigen::Vector3d> HandModel::SampleBackbone(const FingerPose& pose,
                                                       double spacing_m) const {
  std::vector<Eigen::Vector3d> out;
  out.push_back(pose.nodes_m.front());
  for (size_t i = 1; i < pose.nodes_m.size(); ++i) {
    const Eigen::Vector3d& a = pose.nodes_m[i - 1];
    const Eigen::Vector3d& b = pose.nodes_m[i];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int s = 1; s <= steps; ++s) out.push_back(a + (b - a) * (static_cast<double>(s) / steps));
  }
  return out;
}

Eigen::Vector3d HandModel::ScoopEdgeCentre(double progress) const {
  const double psi = std::clamp(progress, 0.0, 1.0) * geometry_.scoop_max_lift_rad;
  return {geometry_.mid_plane_x_m, geometry_.scoop_length_m * std::cos(psi),
          geometry_.scoop_length_m * std::sin(psi)};
}

ClosureState HandModel::FreeClosure(double c) const {
  const double share = geometry_.finger_closure_share;
  const double cc = std::clamp(c, 0.0, 1.0);
  ClosureState st;
  st.left = st.right = std::min(1.0, cc / share);
  st.scoop = std::max(0.0, (cc - share) / (1.0 - share));
  return st;
}

Eigen::Vector3d HandModel::Reference(ReferencePoint p, const FingerSetting& s,
                                     const ClosureState& st) const {
  switch (p) {
    case ReferencePoint::kLeftTip:
      return Finger(Side::kLeft, s.theta_left_rad, st.left).tip_m;
    case ReferencePoint::kRightTip:
      return Finger(Side::kRight, s.theta_right_rad, st.right).tip_m;
    case ReferencePoint::kScoopEdge:
      return ScoopEdgeCentre(st.scoop);
    case ReferencePoint::kLeftPhalanx4:
      return Finger(Side::kLeft, s.theta_left_rad, st.left).phalanx_centres_m.back();
    case ReferencePoint::kRightPhalanx4:
      return Finger(Side::kRight, s.theta_right_rad, st.right).phalanx_centres_m.back();
  }
  throw HandError("unknown reference point");
}

ClosureTracks HandModel::TrackClosure(const FingerSetting& setting,
                                      const std::vector<ReferencePoint>& points,
                                      int samples) const {
  if (samples < 2) {
    throw HandError("TrackClosure: samples = " + std::to_string(samples) + " must be >= 2");
  }
  if (!std::isfinite(setting.theta_left_rad) || !std::isfinite(setting.theta_right_rad)) {
    throw HandError("finger setting: the dovetail angles must be finite numbers [rad]");
  }
  ClosureTracks tracks;
  tracks.points_m.assign(points.size(), {});
  for (size_t k = 0; k < points.size(); ++k) {
    tracks.names.push_back(ReferencePointName(points[k]));
    tracks.points_m[k].reserve(samples);
  }
  for (int j = 0; j < samples; ++j) {
    const ClosureState st = FreeClosure(static_cast<double>(j) / (samples - 1));
    // One forward-kinematics pass per finger per sample, shared by its reference points.
    const FingerPose left = Finger(Side::kLeft, setting.theta_left_rad, st.left);
    const FingerPose right = Finger(Side::kRight, setting.theta_right_rad, st.right);
    for (size_t k = 0; k < points.size(); ++k) {
      Eigen::Vector3d q;
      switch (points[k]) {
        case ReferencePoint::kLeftTip:
          q = left.tip_m;
          break;
        case ReferencePoint::kRightTip:
          q = right.tip_m;
          break;
        case ReferencePoint::kScoopEdge:
          q = ScoopEdgeCentre(st.scoop);
          break;
        case ReferencePoint::kLeftPhalanx4:
          q = left.phalanx_centres_m.back();
          break;
        case ReferencePoint::kRightPhalanx4:
          q = right.phalanx_centres_m.back();
          break;
      }
      tracks.points_m[k].push_back(q);
    }
  }
  return tracks;
}

const char* ReferencePointName(ReferencePoint p) {
  switch (p) {
    case ReferencePoint::kLeftTip:
      return "left_tip";
    case ReferencePoint::kRightTip:
      return "right_tip";
    case ReferencePoint::kScoopEdge:
      return "scoop_edge";
    case ReferencePoint::kLeftPhalanx4:
      return "left_phalanx4";
    case ReferencePoint::kRightPhalanx4:
      return "right_phalanx4";
  }
  return "unknown";
}

const std::vector<NamedConfiguration>& ThesisConfigurations() {
  static const std::vector<NamedConfiguration> kConfigs = {
      {"C1", {0.0, 0.0}, DefaultReferencePoints()},
      {"C2",
       {3 * M_PI / 4, -M_PI / 4},
       {ReferencePoint::kLeftPhalanx4, ReferencePoint::kRightPhalanx4}},
      {"C3", {M_PI / 2, -M_PI / 2}, DefaultReferencePoints()},
  };
  return kConfigs;
}

std::optional<NamedConfiguration> FindConfiguration(const std::string& name) {
  for (const auto& c : ThesisConfigurations()) {
    if (c.name == name) return c;
  }
  return std::nullopt;
}

std::vector<ReferencePoint> DefaultReferencePoints() {
  return {ReferencePoint::kLeftTip, ReferencePoint::kRightTip, ReferencePoint::kScoopEdge};
}

}  // namespace ssg::hand
