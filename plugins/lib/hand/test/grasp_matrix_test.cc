#include "ssg/hand/grasp_matrix.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace ssg::hand {
namespace {

TEST(GraspMatrixTest, HardFingerColumnsMapForceToForceAndMoment) {
  Contact c;
  c.position_m = {0.1, 0.02, -0.03};
  c.frame = ContactFrame(Eigen::Vector3d(0, 0, 1));
  const Eigen::Vector3d p(0.01, 0.0, 0.0);
  const Eigen::MatrixXd G = GraspMatrix({c}, p);
  ASSERT_EQ(G.rows(), 6);
  ASSERT_EQ(G.cols(), 3);
  // A contact force of 2 N along the normal gives that force and (c - p) × f.
  const Eigen::Vector3d f_local(2.0, 0.0, 0.0);
  const Eigen::Matrix<double, 6, 1> w = G * f_local;
  const Eigen::Vector3d f = c.frame * f_local;
  EXPECT_LT((w.head<3>() - f).norm(), 1e-15);
  EXPECT_LT((w.tail<3>() - (c.position_m - p).cross(f)).norm(), 1e-15);
  EXPECT_EQ(GraspMatrix({c}, p, ContactModel::kComplete).cols(), 6);
}

// Tests GII on six contacts at ±r on the axes: G Gᵀ = blockdiag(6 I, 4 r² I), so
// GII = 2 r / √6; and that the contact frames do not change it.
// Tests that a soft finger adds the torsion about the normal (Fig. 2.1c): the fourth
// column of G_i is [0; n̂].
TEST(GraspMatrixTest, SoftFingerAddsTheTorsionAboutTheNormal) {
  Contact c;
  c.position_m = {0.01, 0.02, 0.03};
  c.frame = ContactFrame(Eigen::Vector3d(0, 0, 1));
  const Eigen::MatrixXd G = GraspMatrix({c}, Eigen::Vector3d::Zero(), ContactModel::kSoftFinger);
  ASSERT_EQ(G.cols(), 4);
  EXPECT_LT(G.col(3).head<3>().norm(), 1e-15);
  EXPECT_LT((G.col(3).tail<3>() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  const Eigen::MatrixXd H = GraspMatrix({c}, Eigen::Vector3d::Zero(), ContactModel::kHardFinger);
  EXPECT_LT((G.leftCols(3) - H).norm(), 1e-15);
}

TEST(GraspMatrixTest, OctahedronGiiIsAnalytic) {
  const double r = 0.035;
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {-1.0, 1.0}) {
      Contact c;
      c.position_m = Eigen::Vector3d::Zero();
      c.position_m(axis) = s * r;
      c.frame = ContactFrame(-c.position_m);
      contacts.push_back(c);
    }
  }
  const double gii = GraspIsotropyIndex(GraspMatrix(contacts, Eigen::Vector3d::Zero()));
  EXPECT_NEAR(gii, 2 * r / std::sqrt(6.0), 1e-12);
  for (auto& c : contacts) {
    c.frame = c.frame * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  EXPECT_NEAR(GraspIsotropyIndex(GraspMatrix(contacts, Eigen::Vector3d::Zero())), gii, 1e-12);
}

TEST(GraspMatrixTest, FewerThanTwoContactsAreSingular) {
  Contact c;
  EXPECT_EQ(GraspIsotropyIndex(GraspMatrix({c}, Eigen::Vector3d::Zero())), 0.0);
  EXPECT_EQ(GraspIsotropyIndex(Eigen::MatrixXd()), 0.0);
}

}  // namespace
}  // namespace ssg::hand
