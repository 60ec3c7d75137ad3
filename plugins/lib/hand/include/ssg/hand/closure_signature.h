#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ssg/hand/hand_model.h"
#include "ssg/param_fields.h"

namespace ssg::hand {

using Points = std::vector<Eigen::Vector3d>;

/// An affine map p_f = A p_i + b (the T of thesis eq. 3.2.1, T = [A b; 0 1]).
struct AffineFit {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  /// Rank of the system matrix M (12 for a full fit: >= 4 non-coplanar points).
  int rank = 0;
  /// True when M has rank < 12: the directions the points do not span are taken as
  /// undeformed (minimum-norm correction of the identity), not fitted.
  bool underdetermined = false;
  double rms_residual_m = 0.0;  ///< [m] over all points
  Eigen::Matrix4d T() const;
};

/// Linear least squares of thesis eqs. 3.2.2-3.2.4 (M t = p̂_f). With fewer than four
/// non-coplanar points the system is rank-deficient; the minimum-norm deviation from
/// the identity map is returned and `underdetermined` set. Throws HandError on empty,
/// mismatched or non-finite input.
AffineFit FitAffineLinear(const Points& p_initial, const Points& p_final);

/// Options of the Ceres fits.
struct CeresFitOptions {
  /// [m] scale of the Cauchy loss: residuals well above it count as outliers.
  double loss_scale_m = 0.002;
  int max_iterations = 200;
};

/// The same affine fit with Ceres and a Cauchy loss, for noisy tracks with outliers.
/// Needs >= 4 non-coplanar points (throws HandError otherwise).
AffineFit FitAffineRobust(const Points& p_initial, const Points& p_final,
                          const CeresFitOptions& options = {});

/// The structured fit p_f = U R p_i + b with R in SO(3) on Ceres's quaternion manifold
/// and U = L Lᵀ symmetric positive semi-definite: the polar decomposition A = U R of
/// section 3.2 fitted directly, as a cross-check of LeftPolar. Started from the
/// identity, not from the linear fit, so that it is an independent check.
struct StructuredFit {
  Eigen::Matrix3d U = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double rms_residual_m = 0.0;
  bool converged = false;
};
StructuredFit FitAffineStructured(const Points& p_initial, const Points& p_final,
                                  const CeresFitOptions& options = {});

/// Left polar decomposition A = U R, U = sqrt(A Aᵀ) symmetric PSD, R orthogonal
/// (det R = -1 when det A < 0: then no rotation reproduces A).
struct PolarDecomposition {
  Eigen::Matrix3d U;
  Eigen::Matrix3d R;
};
PolarDecomposition LeftPolar(const Eigen::Matrix3d& A);

/// Which eigenvector of U is the closure direction (see docs/hand.md, "pinch test").
enum class DirectionRule {
  kLargestEigenvalue,   ///< the thesis's literal wording
  kSmallestEigenvalue,  ///< the most contracted axis
  kLargestLogStretch,   ///< the axis whose stretch differs most from 1: |ln λ| largest
};

/// Closure signature (section 3.2): direction v_CS and application point o_h.
struct ClosureSignature {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();           ///< unit vector in {H}
  Eigen::Vector3d application_point_m = Eigen::Vector3d::Zero();  ///< o_h [m] in {H}
  Eigen::Vector3d stretches = Eigen::Vector3d::Ones();            ///< eigenvalues of U, ascending
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();             ///< eigenvectors (columns)
  AffineFit fit;
};

/// The direction from a fitted A: the eigenvector of U picked by `rule` (for
/// kLargestLogStretch, |ln λ| within 1 % of the largest counts as a tie, won by the
/// smallest λ: a closing motion contracts), signed along
/// the mean displacement of the points (or, for a symmetric motion with none, with its
/// largest component negative).
ClosureSignature DirectionFromFit(const AffineFit& fit, const Points& p_initial,
                                  const Points& p_final,
                                  DirectionRule rule = DirectionRule::kLargestLogStretch);

/// Closure signature of tracked reference points: the affine fit from the first to
/// the last sample and o_h = mean of all points of all tracks (section 3.2).
ClosureSignature ComputeClosureSignature(const ClosureTracks& tracks,
                                         DirectionRule rule = DirectionRule::kLargestLogStretch);

/// Closure signature of a setting of the kinematic model.
ClosureSignature ComputeClosureSignature(const HandModel& model, const FingerSetting& setting,
                                         const std::vector<ReferencePoint>& points,
                                         int samples = 41);

/// Thresholds of the selection rule (section 3.2, Fig. 3.9).
struct Thresholds {
  double h_thold_m = 0.097;  ///< [m] thesis value
  double l_thold_m = 0.116;  ///< [m] thesis value

  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("h_thold_m", &h_thold_m,
             {"m", 0.01, 0.5, "objects lower than this are grasped with C1 (thesis: 9.7 cm)"});
    a->Visit("l_thold_m", &l_thold_m,
             {"m", 0.01, 0.5,
              "tall objects longer than this are grasped with C3, else C2 (thesis: 11.6 cm)"});
  }
};

/// h_thold = z of o_h2 and o_h3 (their mean: the thesis says they coincide), l_thold =
/// midpoint of their y components.
Thresholds DeriveThresholds(const ClosureSignature& c2, const ClosureSignature& c3);
/// The same from the model's C2 and C3.
Thresholds DeriveThresholds(const HandModel& model);

/// Table 3.3 of the thesis.
struct ThesisClosureSignature {
  std::string name;
  Eigen::Vector3d v_cs;
  Eigen::Vector3d o_h_m;
};
const std::vector<ThesisClosureSignature>& ThesisTable33();

/// [rad] angle between two directions irrespective of sign (a CS is an axis).
double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Identification of the geometry the thesis leaves out (finger base placement,
/// bend and scoop lift at closure) from Table 3.3, with Ceres (docs/hand.md).
struct IdentificationResult {
  HandGeometry geometry;
  double max_angle_error_rad = 0.0;  ///< over C1-C3
  double max_point_error_m = 0.0;    ///< over C1-C3
  double final_cost = 0.0;
};
/// With `identify_placement` false the finger spacing and base y, z stay at the start's
/// values (the physical placement, docs/hand.md) and only the mid-plane x (an offset of
/// the thesis's {H}), the bend at closure and the scoop lift are identified.
IdentificationResult IdentifyGeometryFromTable33(const HandGeometry& start,
                                                 bool identify_placement = true);

}  // namespace ssg::hand
