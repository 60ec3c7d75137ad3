// The Ceres parts of the closure signature: robust and structured affine fits
// (section 3.2) and the identification of the unknown geometry from Table 3.3. Kept in
// one translation unit so that Ceres's headers are compiled once and stay out of the
// public headers.
#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ssg/hand/closure_signature.h"

namespace ssg::hand {
namespace {

void RequireFullRank(const Points& p_i, const Points& p_f, const char* who) {
  const AffineFit lin = FitAffineLinear(p_i, p_f);  // also checks sizes and finiteness
  if (lin.underdetermined) {
    throw HandError(std::string(who) + ": " + std::to_string(p_i.size()) +
                    " reference points do not determine a 3-D affine map (rank " +
                    std::to_string(lin.rank) +
                    " of 12); give at least 4 non-coplanar points, or use FitAffineLinear, "
                    "which keeps the unobserved directions undeformed");
  }
}

ceres::Solver::Options TightOptions(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  // Noise-free data must reproduce the linear solution to 1e-9: run to machine precision.
  o.function_tolerance = 1e-20;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-16;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  return o;
}

// r = A p_i + b - p_f with t = [A row-major | b] as in eq. 3.2.2's t (12 values).
struct AffineResidual {
  Eigen::Vector3d pi, pf;
  template <typename T>
  bool operator()(const T* t, T* r) const {
    for (int row = 0; row < 3; ++row) {
      r[row] = t[4 * row] * pi.x() + t[4 * row + 1] * pi.y() + t[4 * row + 2] * pi.z() +
               t[4 * row + 3] - pf(row);
    }
    return true;
  }
};

// r = L Lᵀ R p_i + b - p_f, R from a unit quaternion in Eigen's (x, y, z, w) order.
struct StructuredResidual {
  Eigen::Vector3d pi, pf;
  template <typename T>
  bool operator()(const T* q, const T* l, const T* b, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Q(q);
    Eigen::Matrix<T, 3, 3> L;
    L << l[0], T(0), T(0), l[1], l[2], T(0), l[3], l[4], l[5];
    const Eigen::Matrix<T, 3, 1> x = Q * pi.cast<T>();
    const Eigen::Matrix<T, 3, 1> y = L * (L.transpose() * x);
    for (int i = 0; i < 3; ++i) r[i] = y(i) + b[i] - T(pf(i));
    return true;
  }
};

}  // namespace

AffineFit FitAffineRobust(const Points& p_i, const Points& p_f, const CeresFitOptions& options) {
  RequireFullRank(p_i, p_f, "FitAffineRobust");
  if (!(options.loss_scale_m > 0.0) || !std::isfinite(options.loss_scale_m)) {
    throw HandError("FitAffineRobust: loss_scale_m must be a finite number > 0 [m]");
  }
  std::array<double, 12> t = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  ceres::Problem problem;
  for (size_t k = 0; k < p_i.size(); ++k) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<AffineResidual, 3, 12>(new AffineResidual{p_i[k], p_f[k]}),
        new ceres::CauchyLoss(options.loss_scale_m), t.data());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(TightOptions(options.max_iterations), &problem, &summary);
  AffineFit fit;
  double sq = 0.0;
  for (int row = 0; row < 3; ++row) {
    fit.A.row(row) << t[4 * row], t[4 * row + 1], t[4 * row + 2];
    fit.b(row) = t[4 * row + 3];
  }
  for (size_t k = 0; k < p_i.size(); ++k) sq += (fit.A * p_i[k] + fit.b - p_f[k]).squaredNorm();
  fit.rank = 12;
  fit.underdetermined = false;
  fit.rms_residual_m = std::sqrt(sq / p_i.size());
  return fit;
}

StructuredFit FitAffineStructured(const Points& p_i, const Points& p_f,
                                  const CeresFitOptions& options) {
  RequireFullRank(p_i, p_f, "FitAffineStructured");
  std::array<double, 4> q = {0, 0, 0, 1};  // identity, Eigen (x, y, z, w)
  std::array<double, 6> l = {1, 0, 1, 0, 0, 1};
  std::array<double, 3> b = {0, 0, 0};
  ceres::Problem problem;
  for (size_t k = 0; k < p_i.size(); ++k) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StructuredResidual, 3, 4, 6, 3>(
                                 new StructuredResidual{p_i[k], p_f[k]}),
                             nullptr, q.data(), l.data(), b.data());
  }
  problem.SetManifold(q.data(), new ceres::EigenQuaternionManifold);
  ceres::Solver::Summary summary;
  ceres::Solve(TightOptions(options.max_iterations), &problem, &summary);
  StructuredFit fit;
  Eigen::Matrix3d L;
  L << l[0], 0, 0, l[1], l[2], 0, l[3], l[4], l[5];
  fit.U = L * L.transpose();
  fit.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  fit.b = Eigen::Vector3d(b[0], b[1], b[2]);
  double sq = 0.0;
  for (size_t k = 0; k < p_i.size(); ++k) {
    sq += (fit.U * fit.R * p_i[k] + fit.b - p_f[k]).squaredNorm();
  }
  fit.rms_residual_m = std::sqrt(sq / p_i.size());
  fit.converged = summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE;
  return fit;
}

namespace {

constexpr int kIdentifiedParams = 6;
constexpr double kAngleScale = 0.2588190451;  // sin(15°): the direction tolerance
constexpr double kPointScale = 0.015;         // [m] the o_h tolerance

HandGeometry WithParams(HandGeometry g, const double* p) {
  g.mid_plane_x_m = p[0];
  g.finger_spacing_m = p[1];
  g.finger_base_y_m = p[2];
  g.finger_base_z_m = p[3];
  g.flex_max_bend_rad = p[4];
  g.scoop_max_lift_rad = p[5];
  return g;
}

// Residuals of one geometry against Table 3.3, scaled by the tolerances so that a
// residual of 1 is one tolerance: (v × v_thesis)/sin 15° and (o_h - o_h,thesis)/15 mm.
struct Table33Residual {
  HandGeometry base;
  bool operator()(const double* p, double* r) const {
    // Central differences may step just past a bound; the model is smooth there.
    HandGeometry g = WithParams(base, p);
    g.scoop_max_lift_rad = std::max(g.scoop_max_lift_rad, 0.0);
    const HandModel model(g);
    const auto& table = ThesisTable33();
    for (size_t i = 0; i < table.size(); ++i) {
      const auto cfg = *FindConfiguration(table[i].name);
      const ClosureSignature cs = ComputeClosureSignature(model, cfg.setting, cfg.reference_points);
      const Eigen::Vector3d c = cs.direction.cross(table[i].v_cs.normalized()) / kAngleScale;
      const Eigen::Vector3d d = (cs.application_point_m - table[i].o_h_m) / kPointScale;
      for (int k = 0; k < 3; ++k) {
        r[6 * i + k] = c(k);
        r[6 * i + 3 + k] = d(k);
      }
    }
    return true;
  }
};

}  // namespace

IdentificationResult IdentifyGeometryFromTable33(const HandGeometry& start,
                                                 bool identify_placement) {
  start.Validate();
  // Placements within the wrist's width and height, the dovetail at most 5 cm in front
  // of the palm face (the fit runs to that bound: docs/hand.md).
  const std::array<double, kIdentifiedParams> lo = {-0.065, 0.030, -0.020, 0.020, 0.10, 0.001};
  const std::array<double, kIdentifiedParams> hi = {0.065, 0.130, 0.050, 0.150, 1.40, 1.2};
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.logging_type = ceres::SILENT;
  o.num_threads = 1;

  // The cost is not convex (eigenvector picks switch between axes), so a few starts.
  const std::array<double, kIdentifiedParams> given = {
      start.mid_plane_x_m,   start.finger_spacing_m,  start.finger_base_y_m,
      start.finger_base_z_m, start.flex_max_bend_rad, start.scoop_max_lift_rad};
  std::vector<std::array<double, kIdentifiedParams>> starts = {given};
  for (double z : {0.08, 0.12}) {
    for (double bend : {0.4, 0.8}) {
      for (double lift : {0.1, 0.5}) {
        auto s = given;
        s[3] = z;
        s[4] = bend;
        s[5] = lift;
        starts.push_back(s);
      }
    }
  }
  std::array<double, kIdentifiedParams> best{};
  double best_cost = std::numeric_limits<double>::infinity();
  for (auto p : starts) {
    for (int i = 0; i < kIdentifiedParams; ++i) p[i] = std::clamp(p[i], lo[i], hi[i]);
    ceres::Problem problem;
    problem.AddResidualBlock(
        new ceres::NumericDiffCostFunction<Table33Residual, ceres::CENTRAL, 18, kIdentifiedParams>(
            new Table33Residual{start}),
        nullptr, p.data());
    for (int i = 0; i < kIdentifiedParams; ++i) {
      problem.SetParameterLowerBound(p.data(), i, lo[i]);
      problem.SetParameterUpperBound(p.data(), i, hi[i]);
    }
    if (!identify_placement) {
      // Spacing, base y and base z held at the start's (physical) values.
      for (int i : {1, 2, 3}) p[i] = given[i];
      problem.SetManifold(p.data(), new ceres::SubsetManifold(kIdentifiedParams, {1, 2, 3}));
    }
    ceres::Solver::Summary summary;
    ceres::Solve(o, &problem, &summary);
    if (summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      best = p;
    }
  }

  IdentificationResult res;
  res.geometry = WithParams(start, best.data());
  res.final_cost = best_cost;
  const HandModel model(res.geometry);
  for (const auto& row : ThesisTable33()) {
    const auto cfg = *FindConfiguration(row.name);
    const ClosureSignature cs = ComputeClosureSignature(model, cfg.setting, cfg.reference_points);
    res.max_angle_error_rad = std::max(res.max_angle_error_rad, AxisAngle(cs.direction, row.v_cs));
    res.max_point_error_m =
        std::max(res.max_point_error_m, (cs.application_point_m - row.o_h_m).norm());
  }
  return res;
}

}  // namespace ssg::hand
