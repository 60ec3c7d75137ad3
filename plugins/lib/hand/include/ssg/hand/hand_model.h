#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ssg::hand {

/// Thrown for a hand geometry, finger setting or object that cannot be used; the
/// message names the value and what is allowed.
class HandError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Side { kLeft, kRight };

/// Dovetail joint angles of the two fingers (thesis section 3.1, Fig. 3.3).
struct FingerSetting {
  double theta_left_rad = 0.0;   ///< [rad] about the left dovetail axis (pointing to the palm)
  double theta_right_rad = 0.0;  ///< [rad] about the right dovetail axis
};

/// Every dimension of the Soft ScoopGripper, in one place, for the analysis, the
/// simulator and the planner. Frame {H}: origin on the palm face at the scoop hinge,
/// y out of the palm along the fingers and the scoop (the approach direction), z normal
/// to the scoop towards the fingers, x = y × z. See docs/hand.md for every choice.
struct HandGeometry {
  // Table 3.1.
  double wrist_width_m = 0.130;   ///< [m] along x
  double wrist_height_m = 0.105;  ///< [m] along z
  double wrist_depth_m = 0.085;   ///< [m] along -y, behind the palm face
  double finger_width_m = 0.020;  ///< [m] across the bending plane
  int rigid_modules = 4;          ///< rigid phalanxes; flexible modules = rigid_modules - 1
  double rigid_length_m = 0.023;  ///< [m]
  double rigid_height_m = 0.015;  ///< [m] thickness in the bending plane
  double flex_length_m = 0.0175;  ///< [m]
  double flex_height_m = 0.0025;  ///< [m]
  double scoop_width_m = 0.101;   ///< [m] along x
  double scoop_length_m = 0.070;  ///< [m] along y, hinge to edge

  // Not given by the thesis (docs/hand.md, "Choices"): the dovetail axes on the palm face
  // (y = 0) at 8.2 cm, so that C1's open fingers (dovetail_offset_m above the axes) lie
  // at 9.7 cm, the height of Table 3.3's o_h2 and h_thold, and reach the scoop when they
  // close (with the axes at 9.7 cm the simulated C1 fingers missed a 33 mm banana); C2's
  // o_h z is the axis height, 8.2 cm, not Table 3.3's 9.7; the spacing at the upper edge
  // of the window [45, 67] mm where the wrapping contact model ranks the thesis's
  // settings first for the three objects of Table 3.2 (one global value, `ssg gii
  // --spacing-sweep`). The mid-plane x (an offset of the
  // thesis's {H}), the bend at closure and the scoop lift are the Table 3.3
  // identification of the first version (`ssg cs --identify`), kept.
  double mid_plane_x_m = 0.0320;      ///< [m] x of the plane midway between the finger bases
  double finger_spacing_m = 0.0670;   ///< [m] distance between the finger bases along x
  double finger_base_y_m = 0.0;       ///< [m] y of the finger bases (0 = palm face)
  double finger_base_z_m = 0.0820;    ///< [m] height of the finger bases above the scoop
  /// [m] distance of a finger's backbone from its dovetail's rotation axis, on the side
  /// away from its bend direction (docs/hand.md, "Dovetail offset"): turning the dovetail
  /// carries the finger around the axis, so C1's fingers sit this much above the axis
  /// and C3's this much further apart, the opening a tall object passes through.
  double dovetail_offset_m = 0.015;
  double flex_max_bend_rad = 0.934;   ///< [rad] bend of each flexible module when closed
  double scoop_max_lift_rad = 0.001;  ///< [rad] scoop rotation about its hinge when wound

  /// Share of the closing motion spent flexing the fingers before the scoop motor winds
  /// (the state machine of section 3.3.4 winds the scoop only after the fingers closed).
  double finger_closure_share = 0.5;

  /// [m] length of a straight finger: rigid_modules rigid + (rigid_modules-1) flexible.
  double FingerLength() const;
  /// Throws HandError naming the first dimension that is not finite and positive (or
  /// out of its range).
  void Validate() const;
};

/// Where the closing motion is: each in [0, 1], 0 = open.
struct ClosureState {
  double left = 0.0;   ///< progress of the left finger's bend
  double right = 0.0;  ///< progress of the right finger's bend
  double scoop = 0.0;  ///< progress of the scoop's winding
};

/// Backbone of one finger in {H} at one closure.
struct FingerPose {
  /// Base, then the end of every module (rigid and flexible), base to tip.
  std::vector<Eigen::Vector3d> nodes_m;
  /// Centre of every rigid phalanx, base to tip.
  std::vector<Eigen::Vector3d> phalanx_centres_m;
  Eigen::Vector3d tip_m;
};

/// The reference points the thesis tracks (section 3.2, step 2).
enum class ReferencePoint { kLeftTip, kRightTip, kScoopEdge, kLeftPhalanx4, kRightPhalanx4 };
const char* ReferencePointName(ReferencePoint p);

/// Tracked reference points over a closing motion: points_m[k][j] is point k at sample j
/// (j = 0 open, last = closed). Any source may produce it: the kinematic model below
/// or a physics simulator, as the thesis's Gazebo did.
struct ClosureTracks {
  std::vector<std::string> names;
  std::vector<std::vector<Eigen::Vector3d>> points_m;
};

/// Kinematic model of the hand: constant-curvature flexible modules bending equally,
/// driven by one tendon per finger through the differential.
class HandModel {
 public:
  /// Throws HandError if the geometry is not valid.
  explicit HandModel(HandGeometry geometry = HandGeometry{});

  const HandGeometry& geometry() const { return geometry_; }

  /// [m] base of a finger in {H}: the point of its dovetail's rotation axis on the palm.
  Eigen::Vector3d FingerBase(Side side) const;
  /// [m] where the finger's backbone starts at dovetail angle theta: FingerBase moved by
  /// dovetail_offset_m against BendDirection(theta).
  Eigen::Vector3d FingerRoot(Side side, double theta_rad) const;
  /// Unit vector along which the finger bends at dovetail angle theta: -z rotated by
  /// theta about the dovetail axis -y, i.e. (sin θ, 0, -cos θ).
  static Eigen::Vector3d BendDirection(double theta_rad);

  /// Pose of one finger at bend progress in [0, 1].
  FingerPose Finger(Side side, double theta_rad, double progress) const;
  /// Pose of one finger with its own bend [rad] for each flexible module, base to tip
  /// (rigid_modules - 1 of them; negative = bent back). The free closing motion bends
  /// them equally; a finger wrapping an object does not (WrapFingerOn).
  FingerPose FingerWithBends(Side side, double theta_rad,
                             const std::vector<double>& bends_rad) const;
  /// Points along the backbone no more than `spacing_m` apart (for contact search).
  std::vector<Eigen::Vector3d> SampleBackbone(const FingerPose& pose, double spacing_m) const;
  /// [m] centre of the scoop edge at winding progress in [0, 1].
  Eigen::Vector3d ScoopEdgeCentre(double progress) const;

  /// The free closing motion at closure parameter c in [0, 1]: both fingers bend over
  /// [0, finger_closure_share], then the scoop winds.
  ClosureState FreeClosure(double c) const;

  /// Bend progress in [0, 1] at which each finger stops in the closing motion without an
  /// object: on the scoop (a rigid phalanx reaching the scoop plate) or on the other
  /// finger (their backbones one rigid-module height apart), as in the thesis's Gazebo
  /// simulation of the closing hand (section 3.2, step 1). 1 = closes freely.
  struct Stops {
    double left = 1.0;
    double right = 1.0;
  };
  Stops ClosureStops(const FingerSetting& setting) const;

  /// One reference point at a closure state.
  Eigen::Vector3d Reference(ReferencePoint p, const FingerSetting& s, const ClosureState& st) const;

  /// The closing motion sampled at `samples` (>= 2) values of c, for `points`: the free
  /// schedule (FreeClosure) with each finger held where it stops (ClosureStops).
  ClosureTracks TrackClosure(const FingerSetting& setting,
                             const std::vector<ReferencePoint>& points, int samples = 41) const;

 private:
  HandGeometry geometry_;
};

/// A named setting of the thesis with the reference points it tracks (section 3.2).
struct NamedConfiguration {
  std::string name;
  FingerSetting setting;
  std::vector<ReferencePoint> reference_points;
};

/// C1 (0, 0), C2 (3π/4, -π/4), C3 (π/2, -π/2), section 3.1.
const std::vector<NamedConfiguration>& ThesisConfigurations();
/// The named configuration, or nullopt.
std::optional<NamedConfiguration> FindConfiguration(const std::string& name);
/// Reference points used for settings the thesis did not name: the fingertips and the
/// scoop edge, as for C1 and C3.
std::vector<ReferencePoint> DefaultReferencePoints();

}  // namespace ssg::hand
