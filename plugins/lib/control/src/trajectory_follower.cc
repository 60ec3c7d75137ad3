#include "ssg/control/trajectory_follower.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssg::control {
namespace {

[[noreturn]] void Refuse(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

TrajectoryFollower::TrajectoryFollower(std::vector<Point> points, bool has_velocities,
                                       const arm::JointVector& start_q, const Limits& limits)
    : points_(std::move(points)), hermite_(has_velocities) {
  if (points_.empty()) Refuse("the trajectory has no points");
  for (size_t k = 0; k < points_.size(); ++k) {
    const Point& p = points_[k];
    if (!std::isfinite(p.time_s) || p.time_s < 0)
      Refuse(fmt::format("point {}: time_from_start {} s is negative or not finite", k, p.time_s));
    if (k > 0 && !(p.time_s > points_[k - 1].time_s))
      Refuse(fmt::format("point {}: time_from_start {:.6f} s is not after point {}'s {:.6f} s", k,
                         p.time_s, k - 1, points_[k - 1].time_s));
    for (int i = 0; i < arm::kNumJoints; ++i) {
      if (!std::isfinite(p.q_rad[i]))
        Refuse(fmt::format("point {}: position of joint {} is {}", k, i + 1, p.q_rad[i]));
      if (p.q_rad[i] < limits.lower_rad[i] || p.q_rad[i] > limits.upper_rad[i])
        Refuse(
            fmt::format("point {}: joint {} at {:.4f} rad is outside its limits [{:.4f}, {:.4f}]",
                        k, i + 1, p.q_rad[i], limits.lower_rad[i], limits.upper_rad[i]));
      if (!has_velocities) continue;
      if (!std::isfinite(p.qd_radps[i]))
        Refuse(fmt::format("point {}: velocity of joint {} is {}", k, i + 1, p.qd_radps[i]));
      const double vmax = limits.velocity_radps[i] * (1 + limits.velocity_tolerance);
      if (std::abs(p.qd_radps[i]) > vmax)
        Refuse(fmt::format("point {}: joint {} velocity {:.4f} rad/s is above its limit {:.4f}", k,
                           i + 1, p.qd_radps[i], limits.velocity_radps[i]));
    }
  }
  if (!has_velocities)
    for (auto& p : points_) p.qd_radps.setZero();
  if (!start_q.allFinite()) Refuse("the start position is not finite");
  if (points_.front().time_s > 0) {
    Point start;
    start.q_rad = start_q;
    points_.insert(points_.begin(), start);
  } else {
    start_offset_ = start_q - points_.front().q_rad;
    const double off = start_offset_.cwiseAbs().maxCoeff();
    if (off > limits.start_tolerance_rad) {
      int worst = 0;
      start_offset_.cwiseAbs().maxCoeff(&worst);
      Refuse(fmt::format(
          "the first point (t = 0) is {:.4f} rad from the commanded position at joint {} (at most "
          "{:.4f}): plan from the arm's present position, or start the trajectory at t > 0",
          off, worst + 1, limits.start_tolerance_rad));
    }
    blend_s_ = limits.blend_s;
  }
  // Velocities implied by consecutive points (the prepended start included).
  for (size_t k = 1; k < points_.size(); ++k) {
    const double dt = points_[k].time_s - points_[k - 1].time_s;
    for (int i = 0; i < arm::kNumJoints; ++i) {
      const double v = std::abs(points_[k].q_rad[i] - points_[k - 1].q_rad[i]) / dt;
      const double vmax = limits.velocity_radps[i] * (1 + limits.velocity_tolerance);
      if (v > vmax)
        Refuse(fmt::format(
            "points {} -> {}: joint {} would move at {:.4f} rad/s, above its limit {:.4f}", k - 1,
            k, i + 1, v, limits.velocity_radps[i]));
    }
  }
}

TrajectoryFollower::Sample TrajectoryFollower::At(double t_s) const {
  Sample s;
  if (t_s <= points_.front().time_s) {
    s.q_rad = points_.front().q_rad;
    s.qd_radps = points_.front().qd_radps;
  } else if (t_s >= points_.back().time_s) {
    s.q_rad = points_.back().q_rad;
    s.qd_radps.setZero();
  } else {
    const auto it = std::upper_bound(points_.begin(), points_.end(), t_s,
                                     [](double t, const Point& p) { return t < p.time_s; });
    const Point& b = *it;
    const Point& a = *(it - 1);
    const double h = b.time_s - a.time_s;
    const double u = (t_s - a.time_s) / h;
    if (hermite_) {
      const double u2 = u * u, u3 = u2 * u;
      const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                   h11 = u3 - u2;
      const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u,
                   d11 = 3 * u2 - 2 * u;
      s.q_rad = h00 * a.q_rad + h10 * h * a.qd_radps + h01 * b.q_rad + h11 * h * b.qd_radps;
      s.qd_radps =
          (d00 * a.q_rad + d10 * h * a.qd_radps + d01 * b.q_rad + d11 * h * b.qd_radps) / h;
    } else {
      s.q_rad = a.q_rad + u * (b.q_rad - a.q_rad);
      s.qd_radps = (b.q_rad - a.q_rad) / h;
    }
  }
  if (blend_s_ > 0 && t_s < blend_s_) {
    const double x = M_PI * std::max(t_s, 0.0) / blend_s_;
    s.q_rad += 0.5 * (1 + std::cos(x)) * start_offset_;
    s.qd_radps += -0.5 * M_PI / blend_s_ * std::sin(x) * start_offset_;
  }
  s.done = t_s >= duration_s();
  return s;
}

}  // namespace ssg::control
