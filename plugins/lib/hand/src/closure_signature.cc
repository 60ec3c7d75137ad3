#include "ssg/hand/closure_signature.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace ssg::hand {

Eigen::Matrix4d AffineFit::T() const {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = A;
  t.topRightCorner<3, 1>() = b;
  return t;
}

namespace {

void CheckPoints(const Points& p_i, const Points& p_f, const char* who) {
  if (p_i.empty()) throw HandError(std::string(who) + ": no reference points given");
  if (p_i.size() != p_f.size()) {
    std::ostringstream os;
    os << who << ": " << p_i.size() << " initial points but " << p_f.size()
       << " final points; each reference point needs both";
    throw HandError(os.str());
  }
  for (size_t k = 0; k < p_i.size(); ++k) {
    if (!p_i[k].allFinite() || !p_f[k].allFinite()) {
      throw HandError(std::string(who) + ": reference point " + std::to_string(k) +
                      " is not finite (NaN or inf)");
    }
  }
}

}  // namespace

AffineFit FitAffineLinear(const Points& p_i, const Points& p_f) {
  CheckPoints(p_i, p_f, "FitAffineLinear");
  const int n = static_cast<int>(p_i.size());
  // Eq. 3.2.3/3.2.4: M = [M_1; ...; M_n], M_k = blockdiag(p̂_ki^T, p̂_ki^T, p̂_ki^T).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 12);
  Eigen::VectorXd rhs(3 * n);
  Eigen::VectorXd t_identity = Eigen::VectorXd::Zero(12);
  t_identity(0) = t_identity(5) = t_identity(10) = 1.0;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector4d ph;
    ph << p_i[k], 1.0;
    for (int r = 0; r < 3; ++r) M.block<1, 4>(3 * k + r, 4 * r) = ph.transpose();
    rhs.segment<3>(3 * k) = p_f[k];
  }
  // Eq. 3.2.2 solved for the deviation from the identity: where M is rank-deficient
  // the minimum-norm deviation keeps unobserved directions undeformed, instead of the
  // minimum-norm t, which would collapse them towards A = 0.
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(M);
  cod.setThreshold(1e-10);
  const Eigen::VectorXd t = t_identity + cod.solve(rhs - M * t_identity);
  AffineFit fit;
  for (int r = 0; r < 3; ++r) {
    fit.A.row(r) = t.segment<3>(4 * r).transpose();
    fit.b(r) = t(4 * r + 3);
  }
  fit.rank = static_cast<int>(cod.rank());
  fit.underdetermined = fit.rank < 12;
  fit.rms_residual_m = std::sqrt((M * t - rhs).squaredNorm() / n);
  return fit;
}

PolarDecomposition LeftPolar(const Eigen::Matrix3d& A) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  PolarDecomposition pd;
  pd.U = svd.matrixU() * svd.singularValues().asDiagonal() * svd.matrixU().transpose();
  pd.R = svd.matrixU() * svd.matrixV().transpose();
  return pd;
}

double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c));
}

ClosureSignature DirectionFromFit(const AffineFit& fit, const Points& p_i, const Points& p_f,
                                  DirectionRule rule) {
  ClosureSignature cs;
  cs.fit = fit;
  const PolarDecomposition pd = LeftPolar(fit.A);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (pd.U + pd.U.transpose()));
  cs.stretches = es.eigenvalues();
  cs.axes = es.eigenvectors();
  int pick = 2;
  switch (rule) {
    case DirectionRule::kLargestEigenvalue:
      pick = 2;
      break;
    case DirectionRule::kSmallestEigenvalue:
      pick = 0;
      break;
    case DirectionRule::kLargestLogStretch: {
      // A collapsed axis (stretch 0) is the most deformed one of all.
      auto deformation = [&](int i) {
        return std::abs(std::log(std::max(cs.stretches(i), 1e-12)));
      };
      double best = 0.0;
      for (int i = 0; i < 3; ++i) best = std::max(best, deformation(i));
      // A fit from two tracks gives stretches close to λ and 1/λ (C2: 0.412 and 2.43),
      // a near tie that sub-millimetre geometry changes flip. Within 1 % the tie goes
      // to the contraction, as a closing motion contracts (stretches ascend: lowest
      // index).
      for (int i = 2; i >= 0; --i) {
        if (deformation(i) >= 0.99 * best) pick = i;
      }
      break;
    }
  }
  Eigen::Vector3d v = cs.axes.col(pick).normalized();
  Eigen::Vector3d mean_disp = Eigen::Vector3d::Zero();
  double scale = 0.0;
  for (size_t k = 0; k < p_i.size(); ++k) {
    mean_disp += p_f[k] - p_i[k];
    scale += (p_f[k] - p_i[k]).norm();
  }
  const double along = v.dot(mean_disp);
  if (std::abs(along) > 1e-6 * std::max(scale, 1e-12)) {
    if (along < 0) v = -v;
  } else {
    Eigen::Index i;
    v.cwiseAbs().maxCoeff(&i);
    if (v(i) > 0) v = -v;
  }
  cs.direction = v;
  return cs;
}

ClosureSignature ComputeClosureSignature(const ClosureTracks& tracks, DirectionRule rule) {
  if (tracks.points_m.empty()) throw HandError("closure signature: no tracks given");
  Points p_i, p_f;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (const auto& track : tracks.points_m) {
    if (track.size() < 2) {
      throw HandError("closure signature: a track needs at least the initial and the final point");
    }
    p_i.push_back(track.front());
    p_f.push_back(track.back());
    for (const auto& p : track) {
      if (!p.allFinite()) throw HandError("closure signature: a tracked point is not finite");
      sum += p;
      ++count;
    }
  }
  ClosureSignature cs = DirectionFromFit(FitAffineLinear(p_i, p_f), p_i, p_f, rule);
  cs.application_point_m = sum / static_cast<double>(count);
  return cs;
}

ClosureSignature ComputeClosureSignature(const HandModel& model, const FingerSetting& setting,
                                         const std::vector<ReferencePoint>& points, int samples) {
  return ComputeClosureSignature(model.TrackClosure(setting, points, samples));
}

Thresholds DeriveThresholds(const ClosureSignature& c2, const ClosureSignature& c3) {
  Thresholds t;
  t.h_thold_m = 0.5 * (c2.application_point_m.z() + c3.application_point_m.z());
  t.l_thold_m = 0.5 * (c2.application_point_m.y() + c3.application_point_m.y());
  return t;
}

Thresholds DeriveThresholds(const HandModel& model) {
  const auto c2 = *FindConfiguration("C2");
  const auto c3 = *FindConfiguration("C3");
  return DeriveThresholds(ComputeClosureSignature(model, c2.setting, c2.reference_points),
                          ComputeClosureSignature(model, c3.setting, c3.reference_points));
}

const std::vector<ThesisClosureSignature>& ThesisTable33() {
  static const std::vector<ThesisClosureSignature> kTable = {
      {"C1", {0.0467, -0.9163, -0.3978}, {0.026, 0.1, 0.05}},
      {"C2", {0.1962, -0.5248, -0.8283}, {0.034, 0.09, 0.097}},
      {"C3", {0.0, -1.0, -0.0213}, {0.036, 0.135, 0.097}},
  };
  return kTable;
}

}  // namespace ssg::hand
