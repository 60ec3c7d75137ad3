#include "ssg/hand/hand_model.h"

#include <algorithm>
#include <array>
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
  RequireRange("dovetail_offset_m", dovetail_offset_m, 0.0, 0.5 * wrist_height_m, "m");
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

Eigen::Vector3d HandModel::FingerRoot(Side side, double theta_rad) const {
  return FingerBase(side) - geometry_.dovetail_offset_m * BendDirection(theta_rad);
}

Eigen::Vector3d HandModel::BendDirection(double theta_rad) {
  return {std::sin(theta_rad), 0.0, -std::cos(theta_rad)};
}

FingerPose HandModel::Finger(Side side, double theta_rad, double progress) const {
  const double beta = std::clamp(progress, 0.0, 1.0) * geometry_.flex_max_bend_rad;
  return FingerWithBends(side, theta_rad,
                         std::vector<double>(geometry_.rigid_modules - 1, beta));
}

FingerPose HandModel::FingerWithBends(Side side, double theta_rad,
                                      const std::vector<double>& bends_rad) const {
  const HandGeometry& g = geometry_;
  if (static_cast<int>(bends_rad.size()) != g.rigid_modules - 1) {
    throw HandError("FingerWithBends: " + std::to_string(bends_rad.size()) +
                    " bends given, the finger has " + std::to_string(g.rigid_modules - 1) +
                    " flexible modules");
  }
  const Eigen::Vector3d e(0.0, 1.0, 0.0);
  const Eigen::Vector3d n = BendDirection(theta_rad);
  FingerPose pose;
  pose.nodes_m.reserve(2 * g.rigid_modules);
  pose.phalanx_centres_m.reserve(g.rigid_modules);
  Eigen::Vector3d p = FingerRoot(side, theta_rad);
  pose.nodes_m.push_back(p);
  double phi = 0.0;  // tangent angle from e towards n
  for (int k = 0; k < g.rigid_modules; ++k) {
    const Eigen::Vector3d t = std::cos(phi) * e + std::sin(phi) * n;
    pose.phalanx_centres_m.push_back(p + 0.5 * g.rigid_length_m * t);
    p += g.rigid_length_m * t;
    pose.nodes_m.push_back(p);
    if (k + 1 == g.rigid_modules) break;
    // A flexible module bends with constant curvature (equal tendon tension along it).
    const double beta = bends_rad[k];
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

namespace {

// [m] backbone samples on the rigid phalanxes that move (1..n-1) of a pose.
std::vector<Eigen::Vector3d> MovingSamples(const FingerPose& pose) {
  std::vector<Eigen::Vector3d> q;
  for (size_t k = 2; k + 1 < pose.nodes_m.size(); k += 2) {
    const Eigen::Vector3d& a = pose.nodes_m[k];
    const Eigen::Vector3d& b = pose.nodes_m[k + 1];
    for (int s = 0; s <= 6; ++s) q.push_back(a + (b - a) * (s / 6.0));
  }
  return q;
}

}  // namespace

HandModel::Stops HandModel::ClosureStops(const FingerSetting& setting) const {
  const HandGeometry& g = geometry_;
  const double half = 0.5 * g.rigid_height_m;
  const double x0 = g.mid_plane_x_m - 0.5 * g.scoop_width_m;
  const double x1 = g.mid_plane_x_m + 0.5 * g.scoop_width_m;
  // A phalanx is on the scoop plate (top face z = 0, y in [0, L]) when its backbone is
  // half a module from the plate, its top or its front edge.
  auto on_scoop = [&](const std::vector<Eigen::Vector3d>& q) {
    for (const auto& p : q) {
      if (p.x() < x0 - half || p.x() > x1 + half) continue;
      const double dy = std::max({0.0, p.y() - g.scoop_length_m, -p.y()});
      const double dz = std::max(0.0, p.z());
      if (dy * dy + dz * dz < half * half) return true;
    }
    return false;
  };
  auto touch = [&](const FingerPose& a, const FingerPose& b) {
    const auto qa = SampleBackbone(a, 0.006), qb = SampleBackbone(b, 0.006);
    for (const auto& p : qa) {
      for (const auto& r : qb) {
        if ((p - r).squaredNorm() < g.rigid_height_m * g.rigid_height_m) return true;
      }
    }
    return false;
  };
  // Both fingers start together at the same rate (one motor, the differential); each
  // stops where it meets the scoop, both where they meet each other. Coarse steps, then
  // bisection of the first event (0.1 % of the closure).
  auto left_at = [&](double p) { return Finger(Side::kLeft, setting.theta_left_rad, p); };
  auto right_at = [&](double p) { return Finger(Side::kRight, setting.theta_right_rad, p); };
  constexpr int kSteps = 48;
  constexpr int kBisections = 10;
  Stops st;
  bool left_on = true, right_on = true;
  double pl = 0.0, pr = 0.0;
  for (int k = 1; k <= kSteps && (left_on || right_on); ++k) {
    const double p = static_cast<double>(k) / kSteps;
    const double p_prev = static_cast<double>(k - 1) / kSteps;
    // What happens first within (p_prev, p]: find by bisection on the common progress.
    auto event = [&](double q) {
      const FingerPose fl = left_at(left_on ? q : pl), fr = right_at(right_on ? q : pr);
      const bool l = left_on && on_scoop(MovingSamples(fl));
      const bool r = right_on && on_scoop(MovingSamples(fr));
      const bool f = touch(fl, fr);
      return std::array<bool, 3>{l, r, f};
    };
    const auto e = event(p);
    if (!e[0] && !e[1] && !e[2]) {
      if (left_on) pl = p;
      if (right_on) pr = p;
      continue;
    }
    double lo = p_prev, hi = p;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      const auto m = event(mid);
      (m[0] || m[1] || m[2] ? hi : lo) = mid;
    }
    const auto at = event(hi);
    if (left_on) pl = lo;
    if (right_on) pr = lo;
    if (at[2]) {
      left_on = right_on = false;
      break;
    }
    if (at[0]) left_on = false;
    if (at[1]) right_on = false;
    // The other finger goes on: run this step again with the stopped one held.
    --k;
  }
  st.left = pl;
  st.right = pr;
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
  const Stops stops = ClosureStops(setting);
  for (int j = 0; j < samples; ++j) {
    ClosureState st = FreeClosure(static_cast<double>(j) / (samples - 1));
    st.left = std::min(st.left, stops.left);
    st.right = std::min(st.right, stops.right);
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
