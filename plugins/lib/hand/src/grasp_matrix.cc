#include "ssg/hand/grasp_matrix.h"

#include <Eigen/Dense>
#include <cmath>

#include "ssg/hand/hand_model.h"

namespace ssg::hand {

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

Eigen::Matrix3d ContactFrame(const Eigen::Vector3d& inward_normal) {
  const Eigen::Vector3d n = inward_normal.normalized();
  // Any tangent will do for the GII (it is invariant to the choice); take the axis least
  // aligned with n so that the cross product is well conditioned.
  Eigen::Vector3d helper = Eigen::Vector3d::UnitX();
  if (std::abs(n.x()) > 0.9) helper = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t = n.cross(helper).normalized();
  Eigen::Matrix3d r;
  r.col(0) = n;
  r.col(1) = t;
  r.col(2) = n.cross(t);
  return r;
}

Eigen::MatrixXd GraspMatrix(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_m,
                            ContactModel model) {
  // The columns of G_i = P_i R̄_i are the contact frame's forces (n̂, t̂, ô) then its
  // moments (n̂, t̂, ô): a soft finger adds the torsion about n̂ (Fig. 2.1).
  const int cols = model == ContactModel::kHardFinger   ? 3
                   : model == ContactModel::kSoftFinger ? 4
                                                        : 6;
  Eigen::MatrixXd G(6, cols * static_cast<int>(contacts.size()));
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (!c.position_m.allFinite() || !c.frame.allFinite()) {
      throw HandError("GraspMatrix: contact " + std::to_string(i) + " is not finite");
    }
    // Eq. 3.1.2.
    Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
    P.block<3, 3>(3, 0) = Skew(c.position_m - p_m);
    Eigen::Matrix<double, 6, 6> Rbar = Eigen::Matrix<double, 6, 6>::Zero();
    Rbar.block<3, 3>(0, 0) = c.frame;
    Rbar.block<3, 3>(3, 3) = c.frame;
    // Eq. 3.1.3: G_i^T = R̄_i^T P_i^T, so G_i = P_i R̄_i.
    const Eigen::Matrix<double, 6, 6> Gi = P * Rbar;
    G.block(0, cols * static_cast<int>(i), 6, cols) = Gi.leftCols(cols);
  }
  return G;
}

double GraspIsotropyIndex(const Eigen::MatrixXd& G) {
  if (G.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(G);
  const auto& s = svd.singularValues();
  if (s.size() < 6 || s(0) <= 0.0) return 0.0;  // fewer than 6 columns: rank-deficient
  return s(s.size() - 1) / s(0);
}

}  // namespace ssg::hand
