#include "ssg/control/hybrid_force_velocity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssg::control {
namespace {

// Moves `current` towards `target` by at most `max_step`.
double Ramp(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

// First-order low-pass, exact for a constant input over dt.
double LowPass(double filtered, double value, double dt_s, double tau_s) {
  if (tau_s <= 0.0) return value;
  return filtered + (1.0 - std::exp(-dt_s / tau_s)) * (value - filtered);
}

}  // namespace

DebouncedThreshold::DebouncedThreshold(double on, double off, double debounce_s)
    : on_threshold_(on), off_threshold_(off), debounce_s_(debounce_s) {
  if (!(off <= on) || !(debounce_s >= 0.0)) {
    throw std::invalid_argument("DebouncedThreshold: need off <= on and debounce >= 0; got on " +
                                std::to_string(on) + ", off " + std::to_string(off) +
                                ", debounce " + std::to_string(debounce_s) + " s");
  }
}

void DebouncedThreshold::Reset() {
  on_ = false;
  pending_s_ = 0.0;
}

bool DebouncedThreshold::Step(double dt_s, double value) {
  const bool wants_change = on_ ? value < off_threshold_ : value > on_threshold_;
  if (!wants_change) {
    pending_s_ = 0.0;
    return on_;
  }
  pending_s_ += dt_s;
  if (pending_s_ + 1e-12 >= debounce_s_) {
    on_ = !on_;
    pending_s_ = 0.0;
  }
  return on_;
}

HybridForceVelocityController::HybridForceVelocityController(const Params& params)
    : params_(params),
      schedule_(params.schedule),
      table_contact_(params.contact_on_n, params.contact_off_n, params.contact_debounce_s),
      object_contact_(params.object_force_n, params.object_force_n, params.object_debounce_s) {
  if (!(params.force_gain_mps_per_n > 0) || !(params.slide_gain_mps_per_n > 0) ||
      !(params.max_normal_accel_mps2 > 0) || !(params.max_slide_accel_mps2 > 0) ||
      !(params.max_angular_accel_radps2 > 0) || !(params.min_tilt_distance_m > 0) ||
      !(params.vision_contact_overrun_m >= 0) || !(params.object_force_window_m >= 0)) {
    throw std::invalid_argument(
        "HybridForceVelocityController: gains, acceleration limits and min_tilt_distance_m "
        "must be > 0, vision_contact_overrun_m and object_force_window_m >= 0");
  }
}

void HybridForceVelocityController::Start(const Goal& goal) {
  if (goal.n_B.norm() < 1e-9 || goal.tilt_axis_B.norm() < 1e-9) {
    throw std::invalid_argument(
        "HybridForceVelocityController::Start: zero table normal or tilt axis");
  }
  goal_ = goal;
  goal_.n_B.normalize();
  goal_.tilt_axis_B.normalize();
  // The slide is in the table plane whatever the caller's approach axis leans.
  goal_.approach_B = goal.approach_B - goal.approach_B.dot(goal_.n_B) * goal_.n_B;
  if (goal_.approach_B.norm() < 1e-6) {
    throw std::invalid_argument(
        "HybridForceVelocityController::Start: approach axis is parallel to the table normal");
  }
  goal_.approach_B.normalize();
  failure_ = Failure::kNone;
  slide_distance_m_ = 0.0;
  object_met_by_distance_ = false;
  normal_force_filtered_n_ = 0.0;
  along_force_filtered_n_ = 0.0;
  along_baseline_n_ = 0.0;
  baseline_started_ = false;
  table_contact_.Reset();
  object_contact_.Reset();
  Enter(Phase::kDescend);
}

void HybridForceVelocityController::Enter(Phase phase) {
  phase_ = phase;
  phase_time_s_ = 0.0;
}

HybridForceVelocityController::Output HybridForceVelocityController::Step(double dt_s,
                                                                          const Input& in) {
  if (!(dt_s > 0.0)) {
    throw std::invalid_argument("HybridForceVelocityController::Step: dt must be > 0 s, got " +
                                std::to_string(dt_s));
  }
  phase_time_s_ += dt_s;
  const bool table = FilterForces(dt_s, in);

  Output out;
  Targets target;
  switch (phase_) {
    case Phase::kIdle:
    case Phase::kDone:
    case Phase::kFailed:
      break;
    case Phase::kDescend:
      target = DescendTargets(in, table, &out.force_setpoint_n);
      break;
    case Phase::kSlide:
    case Phase::kPostContactSlide:
      out.force_setpoint_n = params_.slide_force_n;
      target = SlideTargets(dt_s, in);
      break;
  }
  RampTo(dt_s, target);

  out.twist_B.head<3>() = v_normal_mps_ * goal_.n_B + v_slide_mps_ * goal_.approach_B;
  out.twist_B.tail<3>() = w_tilt_radps_ * goal_.tilt_axis_B;
  out.phase = phase_;
  out.normal_force_n = normal_force_filtered_n_;
  out.table_contact = table;
  out.close_gripper = phase_ == Phase::kPostContactSlide || phase_ == Phase::kDone;
  return out;
}

bool HybridForceVelocityController::FilterForces(double dt_s, const Input& in) {
  const Params& p = params_;
  const double f_n = in.f_ext_B_n.dot(goal_.n_B);
  const double f_against = -in.f_ext_B_n.dot(goal_.approach_B);
  normal_force_filtered_n_ = LowPass(normal_force_filtered_n_, f_n, dt_s, p.force_filter_tau_s);
  along_force_filtered_n_ = LowPass(along_force_filtered_n_, f_against, dt_s, p.force_filter_tau_s);
  return table_contact_.Step(dt_s, normal_force_filtered_n_);
}

HybridForceVelocityController::Targets HybridForceVelocityController::DescendTargets(
    const Input& in, bool table, double* force_setpoint_n) {
  const Params& p = params_;
  Targets target;
  *force_setpoint_n = schedule_.ForceAt(in.height_m);
  if (table) {
    Enter(Phase::kSlide);
    *force_setpoint_n = p.slide_force_n;
  } else if (phase_time_s_ > p.max_descent_time_s) {
    failure_ = Failure::kTableNotFound;
    Enter(Phase::kFailed);
    return target;
  }
  // Positive error: press harder, i.e. move along -n.
  target.v_normal_mps = -p.force_gain_mps_per_n * (*force_setpoint_n - normal_force_filtered_n_);
  return target;
}

HybridForceVelocityController::Targets HybridForceVelocityController::SlideTargets(
    double dt_s, const Input& in) {
  const Params& p = params_;
  Targets target;
  target.v_normal_mps = -p.force_gain_mps_per_n * (p.slide_force_n - normal_force_filtered_n_);
  target.v_slide_mps =
      std::clamp(p.slide_gain_mps_per_n * normal_force_filtered_n_, 0.0, p.max_slide_speed_mps);
  if (phase_ == Phase::kPostContactSlide && p.hold_height_after_contact) {
    // The fingers' push on the object reads as normal force: no rise, no speed-up.
    target.v_normal_mps = 0.0;
    target.v_slide_mps = std::min(target.v_slide_mps, p.slide_gain_mps_per_n * p.slide_force_n);
  }
  // Eq. 3.3.9 with the angle in feedback: with d the distance still to go, the
  // error falls linearly with the distance slid and vanishes at the object.
  const double d = std::max(in.distance_to_go_m, p.min_tilt_distance_m);
  target.w_tilt_radps = p.tilt_gain * v_slide_mps_ * (goal_.alpha_target_rad - in.alpha_rad) / d;
  target.w_tilt_radps =
      std::clamp(target.w_tilt_radps, -p.max_angular_speed_radps, p.max_angular_speed_radps);

  if (phase_ == Phase::kSlide) {
    if (!WatchForObject(dt_s, in)) target = Targets{};
  } else if (phase_time_s_ >= p.post_contact_slide_s) {
    Enter(Phase::kDone);
    target = Targets{};
  }
  return target;
}

bool HybridForceVelocityController::WatchForObject(double dt_s, const Input& in) {
  const Params& p = params_;
  if (!baseline_started_) {
    along_baseline_n_ = along_force_filtered_n_;
    baseline_started_ = true;
  }
  const double rise = along_force_filtered_n_ - along_baseline_n_;
  const bool armed = phase_time_s_ >= p.object_blanking_s;
  const bool near = p.object_force_window_m <= 0 || in.distance_to_go_m < p.object_force_window_m;
  const bool object = object_contact_.Step(dt_s, armed && near ? rise : 0.0);
  const bool by_distance =
      armed && p.vision_contact_overrun_m > 0 && in.distance_to_go_m < -p.vision_contact_overrun_m;
  if (object || by_distance) {
    object_met_by_distance_ = !object;
    Enter(Phase::kPostContactSlide);
    return true;
  }
  // Track the friction only while nothing is pushing back, so that a slow
  // object contact cannot be absorbed into the baseline.
  if (rise < 0.5 * p.object_force_n || !near) {
    along_baseline_n_ = LowPass(along_baseline_n_, along_force_filtered_n_, dt_s, p.baseline_tau_s);
  }
  if (slide_distance_m_ > p.max_slide_distance_m) {
    failure_ = Failure::kObjectNotFound;
    Enter(Phase::kFailed);
    return false;
  }
  return true;
}

void HybridForceVelocityController::RampTo(double dt_s, const Targets& target) {
  const Params& p = params_;
  const double v_normal_target =
      std::clamp(target.v_normal_mps, -p.max_normal_speed_mps, p.max_normal_speed_mps);
  v_normal_mps_ = Ramp(v_normal_mps_, v_normal_target, p.max_normal_accel_mps2 * dt_s);
  v_slide_mps_ = Ramp(v_slide_mps_, target.v_slide_mps, p.max_slide_accel_mps2 * dt_s);
  w_tilt_radps_ = Ramp(w_tilt_radps_, target.w_tilt_radps, p.max_angular_accel_radps2 * dt_s);
  slide_distance_m_ += v_slide_mps_ * dt_s;
}

const char* ToString(HybridForceVelocityController::Phase phase) {
  using P = HybridForceVelocityController::Phase;
  switch (phase) {
    case P::kIdle:
      return "IDLE";
    case P::kDescend:
      return "DESCEND";
    case P::kSlide:
      return "SLIDE";
    case P::kPostContactSlide:
      return "POST_CONTACT_SLIDE";
    case P::kDone:
      return "DONE";
    case P::kFailed:
      return "FAILED";
  }
  return "UNKNOWN";
}

const char* ToString(HybridForceVelocityController::Failure failure) {
  using F = HybridForceVelocityController::Failure;
  switch (failure) {
    case F::kNone:
      return "none";
    case F::kTableNotFound:
      return "table_not_found";
    case F::kObjectNotFound:
      return "object_not_found";
  }
  return "unknown";
}

}  // namespace ssg::control
