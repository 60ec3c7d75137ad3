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
    double force_gain_mps_per_n = 0.005;
    double max_normal_speed_mps = 0.03;
    double slide_force_n = 1.0;
    double slide_gain_mps_per_n = 0.02;
    double max_slide_speed_mps = 0.03;
    double max_normal_accel_mps2 = 0.5;
    double max_slide_accel_mps2 = 0.05;  // ~0.4 s to 2 cm/s
    double max_angular_accel_radps2 = 1.0;
    double force_filter_tau_s = 0.01;  // ~10 ms average
    double contact_on_n = 0.5;
    double contact_off_n = 0.3;
    double contact_debounce_s = 0.02;
    double object_force_n = 0.6;
    double object_debounce_s = 0.03;
    /// For objects too light to push back (a 12 g tube resists with 0.05 N): the object
    /// also counts as met once the scoop tip is this far past where vision put its
    /// face (Input::distance_to_go_m < -this).
    double vision_contact_overrun_m = 0.0;
    /// Before the window (Input::distance_to_go_m < this) the baseline follows the force
    /// against the slide whatever it is: open fingers sliding along an object wider
    /// than their opening read as a rise (docs/arm.md).
    double object_force_window_m = 0.0;
    double object_blanking_s = 0.5;
    double baseline_tau_s = 0.2;
    double post_contact_slide_s = 2.0;
    /// In kPostContactSlide the force loop would ratchet the hand down on the sensor's
    /// noise if it could only press, and the closing fingers pressing on an object's top
    /// (1.2-4 N on the lying box, docs/sim.md) read as normal force that lifts the hand
    /// and droops the plate against the object's face: true holds the height instead.
    bool hold_height_after_contact = false;
    double max_descent_time_s = 20.0;
    double max_slide_distance_m = 0.3;
    double tilt_gain = 1.0;
    double min_tilt_distance_m = 0.005;
    double max_angular_speed_radps = 0.5;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("schedule", &schedule);
      a->Visit("force_gain_mps_per_n", &force_gain_mps_per_n,
               {"m/s/N", 1e-5, 1.0, "k_f: normal speed per N of force error"});
      a->Visit("max_normal_speed_mps", &max_normal_speed_mps,
               {"m/s", 1e-4, 0.5, "clamp of the normal speed"});
      a->Visit("slide_force_n", &slide_force_n,
               {"N", 0.05, 10.0, "F_n kept against the table while sliding"});
      a->Visit("slide_gain_mps_per_n", &slide_gain_mps_per_n,
               {"m/s/N", 1e-5, 1.0, "k_s: slide speed per N of normal force"});
      a->Visit("max_slide_speed_mps", &max_slide_speed_mps,
               {"m/s", 1e-4, 0.5, "clamp of the slide speed"});
      a->Visit("max_normal_accel_mps2", &max_normal_accel_mps2,
               {"m/s^2", 1e-3, 10.0, "ramp of the normal velocity"});
      a->Visit("max_slide_accel_mps2", &max_slide_accel_mps2,
               {"m/s^2", 1e-3, 10.0, "ramp of the slide velocity"});
      a->Visit("max_angular_accel_radps2", &max_angular_accel_radps2,
               {"rad/s^2", 1e-3, 50.0, "ramp of the tilt velocity"});
      a->Visit("force_filter_tau_s", &force_filter_tau_s,
               {"s", 0.0, 1.0, "low-pass of the measured force"});
      a->Visit("contact_on_n", &contact_on_n, {"N", 0.01, 10.0, "table contact: F_n above this"});
      a->Visit("contact_off_n", &contact_off_n,
               {"N", 0.0, 10.0, "table contact released below this (<= contact_on_n)"});
      a->Visit("contact_debounce_s", &contact_debounce_s,
               {"s", 0.0, 1.0, "time above/below the contact thresholds"});
      a->Visit("object_force_n", &object_force_n,
               {"N", 0.01, 10.0,
                "object contact: rise of the force against the slide above its baseline"});
      a->Visit("object_debounce_s", &object_debounce_s, {"s", 0.0, 1.0, "time the rise must last"});
      a->Visit("vision_contact_overrun_m", &vision_contact_overrun_m,
               {"m", 0.0, 0.3,
                "> 0: the object also counts as met once the scoop tip is this far past the goal's "
                "object distance; 0 = force only (the thesis)"});
      a->Visit("object_force_window_m", &object_force_window_m,
               {"m", 0.0, 0.5,
                "> 0: a force rise counts as the object only within this of the goal's object "
                "distance; 0 = anywhere (the thesis)"});
      a->Visit("object_blanking_s", &object_blanking_s,
               {"s", 0.0, 10.0, "no object detection this soon after the slide starts"});
      a->Visit(
          "baseline_tau_s", &baseline_tau_s,
          {"s", 0.0, 10.0, "low-pass tracking the sliding friction (object detection baseline)"});
      a->Visit("post_contact_slide_s", &post_contact_slide_s,
               {"s", 0.0, 30.0, "slide after the object contact (section 3.3.3: 2 s)"});
      a->Visit("hold_height_after_contact", &hold_height_after_contact,
               {"true: after the object contact the hand keeps its height and slides at most at "
                "k_s slide_force_n; false: the slide's force loop goes on (the thesis)"});
      a->Visit("max_descent_time_s", &max_descent_time_s,
               {"s", 0.1, 300.0, "FAILED table_not_found after this long descending"});
      a->Visit("max_slide_distance_m", &max_slide_distance_m,
               {"m", 0.001, 2.0, "FAILED object_not_found after sliding this far"});
      a->Visit("tilt_gain", &tilt_gain, {"", 0.0, 10.0, "k_alpha of eq. 3.3.9 (1 = the thesis)"});
      a->Visit("min_tilt_distance_m", &min_tilt_distance_m,
               {"m", 1e-4, 1.0, "floor of d in eq. 3.3.9"});
      a->Visit("max_angular_speed_radps", &max_angular_speed_radps,
               {"rad/s", 1e-3, 5.0, "clamp of the tilt speed"});
    }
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
  // The velocities a phase's law asks for, before the clamps and ramps.
  struct Targets {
    double v_normal_mps = 0.0;
    double v_slide_mps = 0.0;
    double w_tilt_radps = 0.0;
  };

  void Enter(Phase phase);
  // Low-passes the force along n and against a; returns the debounced table contact.
  bool FilterForces(double dt_s, const Input& in);
  // kDescend: the force schedule's set point f(h) until the table is found.
  Targets DescendTargets(const Input& in, bool table, double* force_setpoint_n);
  // kSlide and kPostContactSlide: F_n held at slide_force_n, tilt by eq. 3.3.9.
  Targets SlideTargets(double dt_s, const Input& in);
  // kSlide's object detection against the friction baseline; false once the slide
  // has failed (then nothing more is asked of the arm).
  bool WatchForObject(double dt_s, const Input& in);
  void RampTo(double dt_s, const Targets& target);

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
