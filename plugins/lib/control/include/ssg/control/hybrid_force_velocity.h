#pragma once

#include <Eigen/Core>

#include "ssg/control/force_schedule.h"
#include "ssg/control/types.h"

namespace ssg::control {

/// Debounced threshold with hysteresis on a signal: on after the signal stayed above
/// `on` for `debounce_s`, off after it stayed below `off` for `debounce_s`. A spike
/// shorter than the debounce (an arm acceleration seen by the wrist sensor, contact
/// chatter) never switches it.
class DebouncedThreshold {
 public:
  DebouncedThreshold(double on, double off, double debounce_s);
  /// Feeds one sample `dt_s` after the previous; returns the state.
  bool Step(double dt_s, double value);
  bool on() const { return on_; }
  void Reset();

 private:
  double on_threshold_, off_threshold_, debounce_s_;
  bool on_ = false;
  double pending_s_ = 0.0;
};

/// The hybrid force-velocity law of thesis section 3.3.3, as a pure step function.
///
/// Phases (after the pre-grasp pose is reached):
/// - kDescend: move along -n with speed k_f (f(h) - F_n), f(h) the set point of
///   ForceSchedule (Fig. 3.16) and F_n the filtered normal force. In free air F_n = 0,
///   so the descent is fast high up and slows to k_f * 1 N at the table; at the table
///   the force error, not the height, stops the motion.
/// - table contact: F_n above `contact_on_n` for `contact_debounce_s` (hysteresis down
///   to `contact_off_n`) -> kSlide.
/// - kSlide: the normal axis keeps F_n = `slide_force_n` (1 N) with the same law; the
///   hand slides along the approach axis a with speed k_s F_n ("directly proportional
///   to the applied force"), so losing the table stops the slide instead of flying
///   on; it tilts with omega = k_alpha v (alpha* - alpha) / d (eq. 3.3.9, angle in
///   feedback) about the tilt axis.
/// - object contact: the force against the motion, -F . a, rises above its own
///   baseline (the table friction, tracked by a slow filter) by `object_force_n` for
///   `object_debounce_s` -> kPostContactSlide, and close_gripper turns true (section
///   3.3.4: the fingers close while the arm still slides, to pull the object on).
/// - kPostContactSlide: the slide goes on for `post_contact_slide_s` (2 s) -> kDone;
///   with `hold_height_after_contact` the hand keeps its height meanwhile.
/// - kFailed: no table within `max_descent_time_s`, or no object within
///   `max_slide_distance_m` of slide; see failure().
///
/// Every commanded velocity change is rate limited (`max_*_accel`): an acceleration
/// step reads as > 0.3 N of false contact on the wrist sensor (MuJoCo facts note), so
/// speed changes are ramps. kDone and kFailed ramp the twist down to zero; a hard stop
/// is the SafetyMonitor's job.
///
/// Frames: everything in the arm's base frame B. Forces are the external force on the
/// tool (WrenchCompensator output rotated into B): the table pushing up reads +n.
class HybridForceVelocityController {
 public:
  struct Params {
    ForceSchedule::Params schedule;
    double force_gain_mps_per_n = 0.005;  ///< [m/s/N] k_f: normal speed per N of force error
    double max_normal_speed_mps = 0.03;   ///< [m/s] clamp of the normal speed
    double slide_force_n = 1.0;           ///< [N] F_n kept against the table while sliding
    double slide_gain_mps_per_n = 0.02;   ///< [m/s/N] k_s: slide speed per N of normal force
    double max_slide_speed_mps = 0.03;    ///< [m/s]
    double max_normal_accel_mps2 = 0.5;   ///< [m/s^2] ramp of the normal velocity
    double max_slide_accel_mps2 = 0.05;   ///< [m/s^2] ramp of the slide velocity (~0.4 s to 2 cm/s)
    double max_angular_accel_radps2 = 1.0;  ///< [rad/s^2] ramp of the tilt
    double force_filter_tau_s = 0.01;       ///< [s] low-pass of the measured force (~10 ms average)
    double contact_on_n = 0.5;              ///< [N] table contact: above this...
    double contact_off_n = 0.3;             ///< [N] ...released below this
    double contact_debounce_s = 0.02;       ///< [s] ...for this long
    double object_force_n = 0.6;            ///< [N] object contact: rise of -F.a above its baseline
    double object_debounce_s = 0.03;        ///< [s]
    double object_blanking_s = 0.5;  ///< [s] no object detection this soon after the slide starts
    double baseline_tau_s = 0.2;     ///< [s] slow filter tracking the sliding friction
    double post_contact_slide_s = 2.0;     ///< [s] slide after the object contact (section 3.3.3)
    /// true: in kPostContactSlide the hand keeps its height (no normal speed: the force
    /// loop would ratchet it down on the sensor's noise if it could only press) and the
    /// slide speed is capped at k_s `slide_force_n`: the closing fingers pressing on an
    /// object's top (1.2-4 N on the lying box, docs/sim.md) read as normal force and
    /// would lift the hand and droop the plate against the object's face. false: the
    /// force loop of the slide goes on (the thesis).
    bool hold_height_after_contact = false;
    double max_descent_time_s = 20.0;      ///< [s] kFailed/kTableNotFound after this
    double max_slide_distance_m = 0.3;     ///< [m] kFailed/kObjectNotFound after this much slide
    /// [m] > 0: also take the object as met once the scoop tip is this far past where
    /// vision put the object's face (Input::distance_to_go_m < -this), for objects too
    /// light to push back (a 12 g tube resists with 0.05 N). 0 = force only (the thesis).
    double vision_contact_overrun_m = 0.0;
    /// [m] > 0: a force rise counts as the object only once the scoop tip is within this
    /// of where vision put the object's face (Input::distance_to_go_m < this); before, the
    /// baseline follows the force against the slide whatever it is (open fingers sliding
    /// along an object wider than their opening, docs/arm.md). 0 = anywhere (the thesis).
    double object_force_window_m = 0.0;
    double tilt_gain = 1.0;                ///< [-] k_alpha of eq. 3.3.9 (1 = the thesis)
    double min_tilt_distance_m = 0.005;    ///< [m] floor of d in eq. 3.3.9
    double max_angular_speed_radps = 0.5;  ///< [rad/s]
  };

  enum class Phase { kIdle, kDescend, kSlide, kPostContactSlide, kDone, kFailed };
  enum class Failure { kNone, kTableNotFound, kObjectNotFound };

  /// What the grasp asks for, in B.
  struct Goal {
    Eigen::Vector3d n_B = Eigen::Vector3d::UnitZ();  ///< table normal, pointing up
    Eigen::Vector3d approach_B =
        Eigen::Vector3d::UnitX();  ///< slide direction (made orthogonal to n)
    Eigen::Vector3d tilt_axis_B = Eigen::Vector3d::UnitZ();  ///< axis of the tilt omega
    double alpha_target_rad = 0.0;  ///< alpha of the configuration (Fig. 3.17)
  };

  /// One control period's measurements.
  struct Input {
    Eigen::Vector3d f_ext_B_n = Eigen::Vector3d::Zero();  ///< [N] external force on the tool
    double height_m = 0.0;   ///< [m] scoop tip above the table (kinematics + table model)
    double alpha_rad = 0.0;  ///< [rad] current CS angle to the object axis (feedback)
    double distance_to_go_m =
        0.0;  ///< [m] d of eq. 3.3.9: in the x-y plane, to where the scoop meets the object
  };

  struct Output {
    Twist6 twist_B = Twist6::Zero();  ///< commanded [v; omega] of the tool in B
    Phase phase = Phase::kIdle;
    double force_setpoint_n = 0.0;  ///< [N] f(h) or slide_force_n
    double normal_force_n = 0.0;    ///< [N] filtered F_n
    bool table_contact = false;     ///< debounced table contact
    bool close_gripper = false;     ///< true from the object contact on
  };

  explicit HybridForceVelocityController(const Params& params);

  /// Starts a descent (from any phase). Throws std::invalid_argument on a zero normal,
  /// an approach axis parallel to it, or a zero tilt axis.
  void Start(const Goal& goal);
  /// Advances by `dt_s` (> 0) with the measurements `in`.
  Output Step(double dt_s, const Input& in);

  Phase phase() const { return phase_; }
  Failure failure() const { return failure_; }
  /// [s] time in the current phase.
  double phase_time_s() const { return phase_time_s_; }
  /// [m] distance slid so far (commanded).
  double slide_distance_m() const { return slide_distance_m_; }
  /// Whether the last object contact came from vision_contact_overrun_m, not the force.
  bool object_met_by_distance() const { return object_met_by_distance_; }
  const Params& params() const { return params_; }

 private:
  void Enter(Phase phase);

  Params params_;
  ForceSchedule schedule_;
  Goal goal_;
  Phase phase_ = Phase::kIdle;
  Failure failure_ = Failure::kNone;
  double phase_time_s_ = 0.0;
  double slide_distance_m_ = 0.0;
  bool object_met_by_distance_ = false;
  double normal_force_filtered_n_ = 0.0;
  double along_force_filtered_n_ = 0.0;
  double along_baseline_n_ = 0.0;
  bool baseline_started_ = false;
  DebouncedThreshold table_contact_;
  DebouncedThreshold object_contact_;
  double v_normal_mps_ = 0.0;  // signed along n
  double v_slide_mps_ = 0.0;   // along a
  double w_tilt_radps_ = 0.0;  // about the tilt axis
};

/// "IDLE", "DESCEND", ... for logs and status.
const char* ToString(HybridForceVelocityController::Phase phase);
const char* ToString(HybridForceVelocityController::Failure failure);

}  // namespace ssg::control
