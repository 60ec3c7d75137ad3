#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "ssg/gripper/gripper_state_machine.h"
#include "ssg/hand/closure_signature.h"
#include "ssg/hand/hand_model.h"
#include "ssg/sim/world.h"

namespace ssg::sim {

/// What closes the simulated hand.
enum class ClosingDrive {
  /// The gripper's state machine (thesis section 3.3.4, Fig. 3.20) on the simulated
  /// servos, as a trial closes the hand: the finger servo winds towards
  /// `finger_closed_rad` at `flexing_torque_limit_nm`; fingers that stall on each other
  /// or on the scoop raise the load past `contact_torque_nm`, which the state machine
  /// takes for a contact, and it then winds the scoop as well.
  kStateMachine,
  /// The finger servo alone, with the same goal and torque limit; the scoop stays where
  /// its spring holds it (like the kinematic model, whose scoop lift is 0.001 rad).
  kFingersOnly,
};

/// How to close the hand and sample the tracks (docs/sim.md, "Closure signature by
/// simulation").
struct ClosureTrackingOptions {
  ClosingDrive drive = ClosingDrive::kStateMachine;
  /// Goals and torque limits: the state machine's defaults (also for kFingersOnly).
  gripper::GripperStateMachine::Params gripper;
  /// [s] period of the state machine (ssg.gripper.ssg's default control_rate_hz 100).
  double control_period_s = 0.01;
  /// Samples per track, evenly in simulated time from the close command (0: open) to
  /// the moment the hand has settled (last: closed).
  int samples = 41;
  /// [s] the open hand settles this long after the dovetails are turned.
  double open_settle_s = 0.5;
  /// Settled: every tracked point stays within `settle_tolerance_m` [m] of where it was
  /// `settle_window_s` [s] before, and the state machine is done (Ready To Be Extended,
  /// or Flexing with the fingers closed empty).
  double settle_window_s = 0.1;
  double settle_tolerance_m = 1e-4;
  /// [s] of closing after which an unsettled hand is an error.
  double timeout_s = 6.0;
};

/// One simulated closing motion (thesis section 3.2, steps 1-3).
struct SimulatedClosure {
  /// `samples` per reference point in {H}, ready for hand::ComputeClosureSignature.
  hand::ClosureTracks tracks;
  double settle_time_s = 0.0;  ///< [s] from the close command to settled
  gripper::GripperState final_state = gripper::GripperState::kFullExtended;
  /// The state machine saw a load above its contact threshold (the fingers stalled).
  bool contact_detected = false;
  ServoState finger;  ///< at the end
  ServoState scoop;   ///< at the end
};

/// {H} at `p_base_m` in the grasp orientation: y (the approach) along base x, z up
/// (fingers above the scoop, as at a grasp); the default position is 0.32 m above the
/// default table top, with nothing near the hand. The orientation matters: the fingers'
/// spring pre-tilt (HandPhysics::finger_pretilt) makes them straight with {H} z up, as
/// the kinematic model's open fingers are.
Eigen::Isometry3d FreeSpaceHandPose(const Eigen::Vector3d& p_base_m = {0.75, 0.0, 0.30});

/// A world for closing the hand in free space: `hand` and default physics, no objects,
/// the arm holding {H} at X_base_hand (inverse kinematics from q_home). Throws SimError
/// when the pose cannot be reached.
WorldSpec FreeSpaceWorldSpec(const hand::HandGeometry& hand = {},
                             const Eigen::Isometry3d& X_base_hand = FreeSpaceHandPose());

/// Closes the hand of a world built from `spec` in `setting` (the dovetails turned on
/// the open hand, World::SetFingerSetting), with nothing commanded to the arm but
/// holding spec.q_initial_rad, and tracks `points` (World::ReferencePointInHand) until
/// the hand has settled. The world should have nothing near the hand
/// (FreeSpaceWorldSpec): an object would become part of the closing motion. Throws
/// SimError for bad options or when the hand does not settle within the timeout.
SimulatedClosure TrackSimulatedClosure(const WorldSpec& spec, const hand::FingerSetting& setting,
                                       const std::vector<hand::ReferencePoint>& points,
                                       const ClosureTrackingOptions& options = {});

/// Steps 4-5: the simulated closing of one named configuration and its closure
/// signature by the same fit as the kinematic model's (hand::ComputeClosureSignature).
struct SimulatedClosureSignature {
  hand::NamedConfiguration configuration;
  SimulatedClosure closure;
  hand::ClosureSignature signature;
};
SimulatedClosureSignature SimulateClosureSignature(
    const WorldSpec& spec, const hand::NamedConfiguration& configuration,
    const ClosureTrackingOptions& options = {},
    hand::DirectionRule rule = hand::DirectionRule::kLargestLogStretch);

}  // namespace ssg::sim
