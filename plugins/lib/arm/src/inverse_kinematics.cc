#include "ssg/arm/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "ssg/arm/arm_error.h"

namespace ssg::arm {

Eigen::Vector3d OrientationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R_target * R.transpose());
  return aa.axis() * aa.angle();
}

InverseKinematics::InverseKinematics(const RobotModel& model, const Eigen::Isometry3d& X_7_tool)
    : model_(model), X_7_tool_(X_7_tool) {}

namespace {

// J's damped pseudo-inverse. Damping only near a singularity (Maciejewski & Klein 1988):
// λ² grows as the smallest singular value σ of J falls below ε, so that away from
// singularities the step is the exact Gauss-Newton one and converges to the tolerance.
Eigen::Matrix<double, kNumJoints, 6> DampedPseudoInverse(const Jacobian& J,
                                                         const Eigen::Matrix<double, 6, 6>& JJt,
                                                         double damping) {
  const double sigma_min = std::sqrt(std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(JJt, Eigen::EigenvaluesOnly)
               .eigenvalues()
               .minCoeff()));
  constexpr double kEpsilon = 0.05;
  const double lambda2 =
      sigma_min < kEpsilon ? damping * damping * (1 - std::pow(sigma_min / kEpsilon, 2)) : 0.0;
  const Eigen::Matrix<double, 6, 6> I6 = Eigen::Matrix<double, 6, 6>::Identity();
  return J.transpose() *
         Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(JJt + (lambda2 + 1e-12) * I6).solve(I6);
}

// Secondary task: towards the preferred posture, and away from the limits along the
// gradient of Zghal's criterion Σ range² / (4 (u - q)(q - l)), which grows without
// bound at a limit (clipped per joint); only the `active` joints move.
JointVector SecondaryTask(const JointVector& q, const JointVector& lo, const JointVector& hi,
                          const IkOptions& o, const JointVector& active) {
  const JointVector range = hi - lo;
  const Eigen::ArrayXd du = (hi - q).array().max(1e-3), dl = (q - lo).array().max(1e-3);
  const Eigen::ArrayXd grad = range.array().square() * (2 * q.array() - hi.array() - lo.array()) /
                              (4 * du.square() * dl.square());
  JointVector z = o.posture_gain * (o.preferred - q);
  z -= (o.limit_gain * grad).matrix();
  return z.cwiseMax(-o.max_step_rad).cwiseMin(o.max_step_rad).cwiseProduct(active);
}

// One step from q for the pose error e: the damped least-squares step plus the secondary
// task in the null space. Joints held at a limit they are pushed against drop out of
// the Jacobian and the step is recomputed (the clamping loop of Baerlocher & Boulic
// 2004): plain clamping would stall the iteration against the limit. `primary`: the
// primary task's part of the step.
JointVector IkStep(const Jacobian& J_full, const Eigen::Matrix<double, 6, 1>& e,
                   const JointVector& q, const JointVector& lo, const JointVector& hi,
                   const IkOptions& o, JointVector* primary) {
  JointVector active = JointVector::Ones();
  JointVector dq;
  for (int pass = 0; pass < 4; ++pass) {
    const Jacobian J = J_full * active.asDiagonal();
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    const Eigen::Matrix<double, kNumJoints, 6> Jpinv = DampedPseudoInverse(J, JJt, o.damping);
    const JointVector z = SecondaryTask(q, lo, hi, o, active);
    // The projector uses the (nearly) undamped pseudo-inverse: with the damped one the
    // secondary task leaks into the primary near singularities and the iteration
    // settles on an equilibrium short of the target.
    const Eigen::Matrix<double, 6, 6> I6 = Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, kNumJoints, 6> Jpinv_exact =
        J.transpose() * Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(JJt + 1e-9 * I6).solve(I6);
    const Eigen::Matrix<double, kNumJoints, kNumJoints> N =
        Eigen::Matrix<double, kNumJoints, kNumJoints>(active.asDiagonal()) - Jpinv_exact * J;
    *primary = Jpinv * e;
    dq = *primary + N * z;
    bool changed = false;
    for (int i = 0; i < kNumJoints; ++i) {
      if (active[i] == 0) continue;
      if ((q[i] <= lo[i] && dq[i] < 0) || (q[i] >= hi[i] && dq[i] > 0)) {
        active[i] = 0;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return dq;
}

}  // namespace

IkResult InverseKinematics::SolveFrom(const Eigen::Isometry3d& X_target, const JointVector& seed,
                                      const IkOptions& o) const {
  const JointVector lo = model_.lower_limits();
  const JointVector hi = model_.upper_limits();
  JointVector q = seed.cwiseMax(lo).cwiseMin(hi);
  IkResult r;
  IkResult solved;  // the last iterate within tolerance, while the posture refines
  int refine_left = o.refine_iterations;
  BodyPoses X;
  for (int it = 0; it <= o.max_iterations_per_seed; ++it) {
    model_.CalcBodyPoses(q, &X);
    const Eigen::Isometry3d X_tool = X[kNumJoints] * X_7_tool_;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = OrientationError(X_target.linear(), X_tool.linear());
    e.tail<3>() = X_target.translation() - X_tool.translation();
    r.position_error_m = e.tail<3>().norm();
    r.orientation_error_rad = e.head<3>().norm();
    r.iterations = it;
    const bool within = r.position_error_m < o.position_tolerance_m &&
                        r.orientation_error_rad < o.orientation_tolerance_rad;
    if (within) {
      solved = r;
      solved.success = true;
      solved.q = q;
      // Converged: keep stepping the null space towards the secondary task's optimum
      // for a few iterations (the primary error stays second order), so that the
      // solution does not sit wherever the first converged iterate happened to be.
      if (refine_left-- <= 0) break;
    }
    if (it == o.max_iterations_per_seed) break;
    JointVector Jpinv_step_primary;
    JointVector dq =
        IkStep(model_.CalcJacobian(q, X_7_tool_), e, q, lo, hi, o, &Jpinv_step_primary);
    if (within && (dq - Jpinv_step_primary).norm() < 1e-4) break;  // posture settled
    const double m = dq.cwiseAbs().maxCoeff();
    if (m > o.max_step_rad) dq *= o.max_step_rad / m;
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  if (solved.success) {
    solved.iterations = r.iterations;
    return solved;
  }
  r.q = q;
  return r;
}

namespace {

double Flip(double q) { return q < 0 ? q + M_PI : q - M_PI; }

// The arm's shoulder (J1-J3) and wrist (J5-J7) are spherical: Rz(a) Ry(b) Rz(c) =
// Rz(a ± π) Ry(-b) Rz(c ± π), so every solution has up to three exact twins with the
// same pose, out of reach of the null-space motion (which only swings the elbow).
std::vector<JointVector> Twins(const JointVector& q) {
  std::vector<JointVector> out{q};
  JointVector s = q;
  s[0] = Flip(q[0]);
  s[1] = -q[1];
  s[2] = Flip(q[2]);
  out.push_back(s);
  for (int k = 0; k < 2; ++k) {
    JointVector w = out[k];
    w[4] = Flip(w[4]);
    w[5] = -w[5];
    w[6] = Flip(w[6]);
    out.push_back(w);
  }
  return out;
}

}  // namespace

IkResult InverseKinematics::Solve(const Eigen::Isometry3d& X_target,
                                  const std::vector<JointVector>& seeds, const IkOptions& o) const {
  if (!X_target.matrix().allFinite()) throw ArmError("IK target pose has a non-finite value");
  for (const auto& s : seeds)
    if (!s.allFinite()) throw ArmError("IK seed has a non-finite value");
  const JointVector lo = model_.lower_limits();
  const JointVector hi = model_.upper_limits();
  std::mt19937 rng(o.rng_seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  IkResult total;
  IkResult best;
  best.position_error_m = INFINITY;
  const int n = static_cast<int>(seeds.size()) + o.random_seeds;
  for (int k = 0; k < n; ++k) {
    JointVector seed;
    if (k < static_cast<int>(seeds.size())) {
      seed = seeds[k];
    } else {
      for (int i = 0; i < kNumJoints; ++i) seed[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    }
    IkResult r = SolveFrom(X_target, seed, o);
    total.iterations += r.iterations + 1;
    ++total.seeds_tried;
    if (r.success) {
      // Of the solution and its twins, the cheapest (then refined in its own null
      // space) that the caller accepts.
      // Cost: distance to the preferred posture plus Zghal's joint-range criterion, so
      // that a twin sitting on a limit ranks last.
      auto cost = [&](const JointVector& q) {
        const Eigen::ArrayXd du = (hi - q).array().max(1e-9), dl = (q - lo).array().max(1e-9);
        return (q - o.preferred).squaredNorm() +
               0.1 * ((hi - lo).array().square() / (4 * du * dl) - 1).sum();
      };
      std::vector<JointVector> twins = Twins(r.q);
      std::sort(twins.begin(), twins.end(),
                [&](const JointVector& a, const JointVector& b) { return cost(a) < cost(b); });
      for (const JointVector& t : twins) {
        if (((t - lo).array() < 0).any() || ((hi - t).array() < 0).any()) continue;
        IkResult rt = t == r.q ? r : SolveFrom(X_target, t, o);
        if (t != r.q) total.iterations += rt.iterations + 1;
        if (!rt.success) continue;
        if (!o.accept || o.accept(rt.q)) {
          rt.iterations = total.iterations;
          rt.seeds_tried = total.seeds_tried;
          rt.converged_but_refused = total.converged_but_refused;
          return rt;
        }
        ++total.converged_but_refused;
      }
    }
    if (r.position_error_m + r.orientation_error_rad <
        best.position_error_m + best.orientation_error_rad)
      best = r;
  }
  best.success = false;
  best.iterations = total.iterations;
  best.seeds_tried = total.seeds_tried;
  best.converged_but_refused = total.converged_but_refused;
  return best;
}

}  // namespace ssg::arm
