#pragma once

#include <Eigen/Core>
#include <vector>

namespace ssg::hand {

/// A contact on the object: position c_i [m] and frame R_i = (n̂ t̂ ô), n̂ the inward
/// normal (into the object), all in the inertial frame {N} (here {H}).
struct Contact {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

/// What each contact transmits.
enum class ContactModel {
  kHardFinger,  ///< force only (3 components per contact): SynGrasp's default
  kSoftFinger,  ///< force and the torsion about the normal (4 per contact), Fig. 2.1c
  kComplete,    ///< force and torque (6 per contact): G_i^T of eq. 3.1.3 as printed
};

/// Grasp matrix G (6 × 3n or 6 × 6n) of section 3.1: G_i^T = R̄_i^T P_i^T (eq. 3.1.3)
/// with P_i = [I 0; S(c_i - p) I] (eq. 3.1.2), restricted to the force rows of the
/// contact frame for hard-finger contacts. `p` [m] is the object reference point (CM).
Eigen::MatrixXd GraspMatrix(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_m,
                            ContactModel model = ContactModel::kHardFinger);

/// Grasp Isotropy Index σ_min(G)/σ_max(G) (section 3.1); 0 for an empty G.
double GraspIsotropyIndex(const Eigen::MatrixXd& G);

/// Skew matrix S(a) with S(a) b = a × b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& a);

/// An orthonormal contact frame (n̂ t̂ ô) whose first column is `inward_normal`.
Eigen::Matrix3d ContactFrame(const Eigen::Vector3d& inward_normal);

}  // namespace ssg::hand
