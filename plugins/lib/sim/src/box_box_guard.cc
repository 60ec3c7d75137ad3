#include "box_box_guard.h"

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <mutex>

// MuJoCo's collision table (engine_collision_driver.h; exported by libmujoco, not in its
// public headers).
typedef int (*mjfCollision)(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                            mjtNum margin);
extern "C" mjfCollision mjCOLLISIONFUNC[mjNGEOMTYPES][mjNGEOMTYPES];

namespace ssg::sim::internal {
namespace {

// [m] slack of the checks: well above round-off, far below a phantom's depth.
constexpr double kTolerance = 1e-4;

mjfCollision g_original = nullptr;
std::atomic<long> g_dropped{0};

struct Box {
  Eigen::Vector3d c, h;
  Eigen::Matrix3d R;  // columns: the box axes in the world
};

Box GetBox(const mjData* d, const mjModel* m, int g) {
  Box b;
  b.c = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  b.h = Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g);
  b.R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  return b;
}

// Projection of the box on the unit axis n: [centre - radius, centre + radius].
void Project(const Box& b, const Eigen::Vector3d& n, double* lo, double* hi) {
  const double r = (b.R.transpose() * n).cwiseAbs().dot(b.h);
  const double c = b.c.dot(n);
  *lo = c - r;
  *hi = c + r;
}

// How far p lies outside the box (0 inside).
double Outside(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (b.R.transpose() * (p - b.c)).cwiseAbs() - b.h;
  return q.cwiseMax(0.0).norm();
}

int GuardedBoxBox(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                  mjtNum margin) {
  const int n = g_original(m, d, con, g1, g2, margin);
  const Box a = GetBox(d, m, g1), b = GetBox(d, m, g2);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(con[i].pos), normal(con[i].frame);
    const double depth = std::max(0.0, -con[i].dist);
    double alo, ahi, blo, bhi;
    Project(a, normal, &alo, &ahi);
    Project(b, normal, &blo, &bhi);
    const double overlap = std::min(ahi, bhi) - std::max(alo, blo);
    const double slack = depth / 2 + margin + kTolerance;
    const bool real =
        depth <= overlap + margin + kTolerance && Outside(a, p) <= slack && Outside(b, p) <= slack;
    if (!real) {
      ++g_dropped;
      continue;
    }
    if (kept != i) con[kept] = con[i];
    ++kept;
  }
  return kept;
}

}  // namespace

void InstallBoxBoxGuard() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_original = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX];
    if (g_original) mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = GuardedBoxBox;
  });
}

long BoxBoxContactsDropped() { return g_dropped.load(); }

}  // namespace ssg::sim::internal
