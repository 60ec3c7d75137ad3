#include "mujoco_snapshot_caster.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssg::sim {
namespace {

namespace sp = ssg::perception;

// A geom as the analytic caster takes it: a shape filling `size_m` (full extents) about
// X_world_shape, its round axis along local z.
struct Stand {
  sp::Shape shape = sp::Shape::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_world_shape = Eigen::Isometry3d::Identity();
};

// mj_ray's own rule (engine_ray.c, ray_eliminate): a geom whose colour, or whose
// material's colour, has alpha 0 is not seen.
bool Invisible(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  return mat >= 0 ? m->mat_rgba[4 * mat + 3] == 0 : m->geom_rgba[4 * g + 3] == 0;
}

// The bounding box of a mesh's vertices in its geom's frame (MuJoCo stores them there).
bool MeshBox(const mjModel* m, int g, Eigen::Vector3d* center, Eigen::Vector3d* size) {
  const int mesh = m->geom_dataid[g];
  if (mesh < 0 || m->mesh_vertnum[mesh] <= 0) return false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  for (int i = 0; i < m->mesh_vertnum[mesh]; ++i, v += 3) {
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  *center = (lo + hi) / 2;
  *size = hi - lo;
  return true;
}

// The stand-in of geom g at its current pose; false for a type without one.
bool StandIn(const mjModel* m, const mjData* d, int g, const SnapshotOptions& options, Stand* out) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  // geom_xmat is row-major.
  X.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  const mjtNum* s = m->geom_size + 3 * g;
  out->X_world_shape = X;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
      out->shape = sp::Shape::kBox;
      out->size_m = 2 * Eigen::Vector3d(s[0], s[1], s[2]);
      return true;
    case mjGEOM_SPHERE:
      out->shape = sp::Shape::kSphere;
      out->size_m = Eigen::Vector3d::Constant(2 * s[0]);
      return true;
    case mjGEOM_CAPSULE:
      // MuJoCo: radius, half-length of the cylinder part, along z. The analytic
      // capsule's size is its full extent, caps included (ray_caster.cc).
      out->shape = sp::Shape::kCapsule;
      out->size_m = Eigen::Vector3d(2 * s[0], 2 * s[0], 2 * s[1] + 2 * s[0]);
      return true;
    case mjGEOM_CYLINDER:
      out->shape = sp::Shape::kCylinder;
      out->size_m = Eigen::Vector3d(2 * s[0], 2 * s[0], 2 * s[1]);
      return true;
    case mjGEOM_ELLIPSOID:
      out->shape = sp::Shape::kEllipsoid;
      out->size_m = 2 * Eigen::Vector3d(s[0], s[1], s[2]);
      return true;
    case mjGEOM_PLANE: {
      // The surface is local z = 0, seen from +z; sizes <= 0 mean unbounded.
      const double t = options.plane_thickness_m;
      out->shape = sp::Shape::kBox;
      out->size_m = Eigen::Vector3d(s[0] > 0 ? 2 * s[0] : options.infinite_plane_side_m,
                                    s[1] > 0 ? 2 * s[1] : options.infinite_plane_side_m, t);
      out->X_world_shape = X * Eigen::Translation3d(0, 0, -t / 2);
      return true;
    }
    case mjGEOM_MESH: {
      Eigen::Vector3d center, size;
      if (!MeshBox(m, g, &center, &size)) return false;
      out->shape = sp::Shape::kBox;
      out->size_m = size;
      out->X_world_shape = X * Eigen::Translation3d(center);
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

MujocoSnapshotCaster::MujocoSnapshotCaster(const SnapshotOptions& options) : options_(options) {
  // The bins' geometry: a bin is the gnomonic image of a square of its cube face, a
  // convex spherical quadrilateral, so the cap about its centre through its farthest
  // corner holds all of it.
  const int n = 6 * kBins * kBins;
  bin_center_.resize(n);
  bin_cos_.resize(n);
  bin_sin_.resize(n);
  auto on_face = [](int axis, double sign, double u, double v) {
    Eigen::Vector3d p;
    p[axis] = sign;
    p[(axis + 1) % 3] = u;
    p[(axis + 2) % 3] = v;
    return p.normalized();
  };
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    for (int i = 0; i < kBins; ++i) {
      for (int j = 0; j < kBins; ++j) {
        const double u0 = -1 + 2.0 * i / kBins, u1 = -1 + 2.0 * (i + 1) / kBins;
        const double v0 = -1 + 2.0 * j / kBins, v1 = -1 + 2.0 * (j + 1) / kBins;
        const int b = (face * kBins + i) * kBins + j;
        const Eigen::Vector3d c = on_face(axis, sign, (u0 + u1) / 2, (v0 + v1) / 2);
        double cos_corner = 1.0;
        for (double u : {u0, u1}) {
          for (double v : {v0, v1})
            cos_corner = std::min(cos_corner, c.dot(on_face(axis, sign, u, v)));
        }
        bin_center_[b] = c;
        bin_cos_[b] = cos_corner;
        bin_sin_[b] = std::sqrt(std::max(0.0, 1 - cos_corner * cos_corner));
      }
    }
  }
}

int MujocoSnapshotCaster::BinOf(const Eigen::Vector3d& d) {
  const Eigen::Vector3d a = d.cwiseAbs();
  const int axis = a.x() >= a.y() ? (a.x() >= a.z() ? 0 : 2) : (a.y() >= a.z() ? 1 : 2);
  const int face = 2 * axis + (d[axis] >= 0 ? 0 : 1);
  const double inv = 1.0 / a[axis];
  const int i =
      std::clamp(static_cast<int>((d[(axis + 1) % 3] * inv + 1) * 0.5 * kBins), 0, kBins - 1);
  const int j =
      std::clamp(static_cast<int>((d[(axis + 2) % 3] * inv + 1) * 0.5 * kBins), 0, kBins - 1);
  return (face * kBins + i) * kBins + j;
}

void MujocoSnapshotCaster::BinGroups(const Eigen::Vector3d& viewpoint) {
  // A ray from the viewpoint meets a bounding sphere (centre at distance L, radius r)
  // only within the cone of half-angle alpha = asin(r / L) about the centre's direction;
  // its bin's centre is within the bin's angle beta of the ray: so a group belongs to
  // every bin whose centre is within alpha + beta of the group's centre.
  const int n = static_cast<int>(bin_center_.size());
  struct Cone {
    Eigen::Vector3d axis;
    double cos_a, sin_a;
    bool everywhere;
  };
  std::vector<Cone> cones(groups_.size());
  for (size_t k = 0; k < groups_.size(); ++k) {
    const Eigen::Vector3d v = groups_[k].center - viewpoint;
    const double l = v.norm(), r = groups_[k].radius;
    Cone& c = cones[k];
    c.everywhere = !(l > r * (1 + 1e-9));
    if (c.everywhere) continue;
    c.axis = v / l;
    c.sin_a = r / l;
    c.cos_a = std::sqrt(1 - c.sin_a * c.sin_a);
  }
  bin_start_.assign(n + 1, 0);
  bin_groups_.clear();
  for (int b = 0; b < n; ++b) {
    bin_start_[b] = static_cast<int>(bin_groups_.size());
    for (size_t k = 0; k < cones.size(); ++k) {
      const Cone& c = cones[k];
      bool in = c.everywhere;
      if (!in) {
        // cos(alpha + beta), or "always" once alpha + beta reaches pi.
        const double cos_ab = c.cos_a * bin_cos_[b] - c.sin_a * bin_sin_[b];
        const double sin_ab = c.sin_a * bin_cos_[b] + c.cos_a * bin_sin_[b];
        in = sin_ab < 0 || c.axis.dot(bin_center_[b]) >= cos_ab - 1e-9;
      }
      if (in) bin_groups_.push_back(static_cast<int>(k));
    }
  }
  bin_start_[n] = static_cast<int>(bin_groups_.size());
  viewpoint_ = viewpoint;
  binned_ = true;
}

void MujocoSnapshotCaster::Update(const mjModel_* model, const mjData_* data,
                                  const Eigen::Vector3d& viewpoint) {
  Update(model, data);
  BinGroups(viewpoint);
}

void MujocoSnapshotCaster::Update(const mjModel_* model, const mjData_* data) {
  const mjModel* m = model;
  const mjData* d = data;
  binned_ = false;
  groups_.clear();
  num_shapes_ = 0;
  num_skipped_ = 0;
  // Bounding spheres of each body's shapes, to bound the body's group below.
  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> spheres;
  std::vector<int> group_of_body(m->nbody, -1);
  for (int g = 0; g < m->ngeom; ++g) {
    const int group = std::clamp(m->geom_group[g], 0, mjNGROUP - 1);
    if ((options_.excluded_groups >> group & 1u) != 0 || Invisible(m, g)) continue;
    Stand s;
    if (!StandIn(m, d, g, options_, &s)) {
      ++num_skipped_;
      continue;
    }
    const int body = m->geom_bodyid[g];
    if (group_of_body[body] < 0) {
      group_of_body[body] = static_cast<int>(groups_.size());
      groups_.emplace_back();
      groups_.back().body = body;
      spheres.emplace_back();
    }
    const int k = group_of_body[body];
    groups_[k].shapes.AddBody(s.shape, s.size_m, s.X_world_shape, 2);
    // The analytic caster's own bounding sphere of the shape.
    spheres[k].push_back({s.X_world_shape.translation(), 0.5 * s.size_m.norm() + 1e-6});
    ++num_shapes_;
  }
  for (size_t k = 0; k < groups_.size(); ++k) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& [c, r] : spheres[k]) {
      lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(r));
      hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(r));
    }
    Group& group = groups_[k];
    group.center = (lo + hi) / 2;
    group.radius = 0;
    for (const auto& [c, r] : spheres[k]) {
      group.radius = std::max(group.radius, (c - group.center).norm() + r);
    }
  }
}

bool MujocoSnapshotCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double max_distance_m, perception::RayHit* hit) const {
  double best_t = max_distance_m;
  bool found = false;
  perception::RayHit h;
  auto cast = [&](const Group& group) {
    const Eigen::Vector3d v = group.center - origin;
    const double tc = v.dot(direction);
    const double r = group.radius;
    if (tc < -r || tc - r > best_t) return;
    if (v.squaredNorm() - tc * tc > r * r) return;
    if (!group.shapes.Cast(origin, direction, best_t, &h)) return;
    best_t = h.distance_m;
    found = true;
    if (hit) {
      *hit = h;
      hit->body = group.body;
    }
  };
  if (binned_ && origin == viewpoint_) {
    const int b = BinOf(direction);
    for (int i = bin_start_[b]; i < bin_start_[b + 1]; ++i) cast(groups_[bin_groups_[i]]);
  } else {
    for (const Group& group : groups_) cast(group);
  }
  return found;
}

}  // namespace ssg::sim
