#include "ssg/perception/tabletop_segmenter.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "splitmix.h"

namespace ssg::perception {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool Valid(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

double Cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// A ToF pixel straddling a depth edge reports a depth between the two surfaces: it is
// far in depth from both neighbours on one image axis. A true edge pixel has a
// neighbour on its own surface; a missing neighbour counts as far.
bool IsFlyingPixel(const float* xyz, size_t i, int W, int H, float jump) {
  const int u = static_cast<int>(i % W), v = static_cast<int>(i / W);
  const float z = xyz[3 * i + 2];
  auto far = [&](int uu, int vv) {
    if (uu < 0 || vv < 0 || uu >= W || vv >= H) return false;  // the border is not an edge
    const float zn = xyz[3 * (static_cast<size_t>(vv) * W + uu) + 2];
    return !(std::abs(zn - z) <= jump);  // NaN compares false: far
  };
  return (far(u - 1, v) && far(u + 1, v)) || (far(u, v - 1) && far(u, v + 1));
}

// Andrew's monotone chain; `pts` is sorted in place.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d>& pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const size_t n = pts.size();
  if (n < 3) return pts;
  std::vector<Eigen::Vector2d> h(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && Cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = n - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross2(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Direction of the minimum-area enclosing rectangle: one of its sides is collinear with
// a hull edge (Freeman & Shapira 1975), so trying every edge is exact.
Eigen::Vector2d MinAreaRectAxis(const std::vector<Eigen::Vector2d>& hull) {
  Eigen::Vector2d best_axis(1, 0);
  double best_area = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    const double len = e.norm();
    if (len < 1e-9) continue;
    e /= len;
    const Eigen::Vector2d f(-e.y(), e.x());
    double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9;
    for (const auto& p : hull) {
      const double a = p.dot(e), b = p.dot(f);
      a0 = std::min(a0, a);
      a1 = std::max(a1, a);
      b0 = std::min(b0, b);
      b1 = std::max(b1, b);
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best_area) {
      best_area = area;
      best_axis = e;
    }
  }
  return best_axis;
}

// Area of a convex polygon over the area of its bounding rectangle along `axis`.
double FillRatio(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& axis) {
  if (hull.size() < 3) return 1.0;
  const Eigen::Vector2d perp(-axis.y(), axis.x());
  double area = 0, a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& p = hull[i];
    const Eigen::Vector2d& q = hull[(i + 1) % hull.size()];
    area += p.x() * q.y() - q.x() * p.y();
    a0 = std::min(a0, p.dot(axis));
    a1 = std::max(a1, p.dot(axis));
    b0 = std::min(b0, p.dot(perp));
    b1 = std::max(b1, p.dot(perp));
  }
  const double rect = (a1 - a0) * (b1 - b0);
  return rect > 0 ? 0.5 * std::abs(area) / rect : 1.0;
}

// Major principal axis of the area of a polygon (second moments by Green's theorem),
// independent of how densely its inside was sampled.
Eigen::Vector2d PrincipalAxis(const std::vector<Eigen::Vector2d>& hull) {
  if (hull.size() < 3) return Eigen::Vector2d(1, 0);
  double a = 0, cx = 0, cy = 0, ixx = 0, iyy = 0, ixy = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& p = hull[i];
    const Eigen::Vector2d& q = hull[(i + 1) % hull.size()];
    const double c = p.x() * q.y() - q.x() * p.y();
    a += c;
    cx += (p.x() + q.x()) * c;
    cy += (p.y() + q.y()) * c;
    ixx += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * c;
    iyy += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * c;
    ixy += (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) * c;
  }
  a *= 0.5;
  if (std::abs(a) < 1e-12) return Eigen::Vector2d(1, 0);
  cx /= 6 * a;
  cy /= 6 * a;
  // Central moments: sum x^2 dA etc. about the centroid.
  const double sxx = iyy / 12 - a * cx * cx;
  const double syy = ixx / 12 - a * cy * cy;
  const double sxy = ixy / 24 - a * cx * cy;
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  return Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

// Least-squares plane through points: unit normal and offset (n . p + d = 0).
bool FitPlane(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3d* n, double* d) {
  if (pts.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  *n = es.eigenvectors().col(0).normalized();
  *d = -n->dot(mean);
  return true;
}

// The organized cloud being segmented: pixel i = v W + u has its point at xyz + 3 i.
struct Image {
  const float* xyz;
  int W, H;
};

// A plane n . p + d = 0, n unit, in the camera frame.
struct Plane {
  Eigen::Vector3d n;
  double d;
};

// RANSAC's best hypothesis: its plane and its score, the points on it among the
// `scored` ones (-1: no hypothesis could be scored).
struct PlaneHypothesis {
  Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  float d = 0;
  int score = -1;
  size_t scored = 0;
};

// One connected component: members[begin, end); `border` when it touches the image border.
struct Cluster {
  size_t begin, end;
  bool border;
};

// The table's in-plane axes in the base and the camera frame, u along the base x (or
// any in-plane axis when the table is steep), with the table plane in the camera frame:
// a footprint is 2D in (u, v).
struct TableFrame {
  Plane cam;
  Eigen::Vector3d n_base, u_base, v_base, u_cam, v_cam;
};

// Step 4's buffers, reused from cluster to cluster.
struct BoxScratch {
  std::vector<float> mean_dist;
  std::vector<Eigen::Vector2d> footprint, hull_input;
  std::vector<double> heights;
};

// Why the buffer is not an organized cloud of width x height points, or "".
std::string CloudError(const float* xyz, size_t num_floats, uint32_t width, uint32_t height) {
  // width * height fits in 64 bits; 3 * width * height may not (a sample from the bus
  // can say anything), so the float count is divided, never the point count multiplied.
  const size_t n = static_cast<size_t>(width) * height;
  if (n == 0) return "empty cloud (width or height is 0)";
  if (num_floats % 3 != 0 || num_floats / 3 != n || xyz == nullptr) {
    return "malformed cloud: " + std::to_string(num_floats) + " floats, expected 3 * " +
           std::to_string(width) + " * " + std::to_string(height) + " = 3 * " +
           std::to_string(n);
  }
  return {};
}

// The valid points of every `stride`-th pixel of every `stride`-th row.
void SampleValidPoints(const float* xyz, uint32_t width, uint32_t height, int stride,
                       std::vector<Eigen::Vector3f>* sample) {
  sample->clear();
  for (uint32_t v = 0; v < height; v += stride) {
    for (uint32_t u = 0; u < width; u += stride) {
      const float* p = xyz + 3 * (static_cast<size_t>(v) * width + u);
      if (Valid(p)) sample->emplace_back(p[0], p[1], p[2]);
    }
  }
}

// The dominant plane within max_plane_tilt_rad of level by RANSAC (section 3.3.1).
PlaneHypothesis FindDominantPlane(const std::vector<Eigen::Vector3f>& sample,
                                  const Eigen::Vector3d& up_cam,
                                  const TabletopSegmenterParams& params, uint64_t* rng_state) {
  using internal::NextU64;
  // Scoring every hypothesis on at most 2000 sampled points keeps RANSAC under a
  // millisecond; the winner is then refined on all sampled inliers.
  const size_t score_step = std::max<size_t>(1, sample.size() / 2000);
  const double cos_tilt = std::cos(std::min(params.max_plane_tilt_rad, M_PI));
  const float thr = static_cast<float>(params.plane_threshold_m);
  PlaneHypothesis best;
  for (int it = 0; it < params.plane_iterations; ++it) {
    const auto& a = sample[NextU64(rng_state) % sample.size()];
    const auto& b = sample[NextU64(rng_state) % sample.size()];
    const auto& c = sample[NextU64(rng_state) % sample.size()];
    Eigen::Vector3f nrm = (b - a).cross(c - a);
    const float len = nrm.norm();
    if (len < 1e-6f) continue;
    nrm /= len;
    if (params.max_plane_tilt_rad < M_PI && std::abs(nrm.cast<double>().dot(up_cam)) < cos_tilt) {
      continue;
    }
    const float d = -nrm.dot(a);
    int score = 0;
    for (size_t i = 0; i < sample.size(); i += score_step) {
      score += std::abs(nrm.dot(sample[i]) + d) < thr;
    }
    if (score > best.score) {
      best.score = score;
      best.n = nrm;
      best.d = d;
    }
  }
  best.scored = (sample.size() + score_step - 1) / score_step;
  return best;
}

std::string NoTablePlaneStatus(const PlaneHypothesis& best, const TabletopSegmenterParams& params) {
  return "no table plane: the best plane holds " +
         std::to_string(best.score < 0 ? 0 : 100 * best.score / best.scored) + "% of the points, " +
         std::to_string(static_cast<int>(100 * params.min_plane_fraction)) + "% needed (within " +
         std::to_string(params.max_plane_tilt_rad) + " rad of level)";
}

// The hypothesis refined by least squares on the sampled points within `threshold_m`,
// then again within half of it, its normal pointing to the camera's side. `inliers`:
// the points of the second fit (untouched when the first fails).
Plane RefinePlane(const std::vector<Eigen::Vector3f>& sample, const PlaneHypothesis& best,
                  double threshold_m, int* inliers) {
  Eigen::Vector3d n_cam = best.n.cast<double>();
  double d_cam = best.d;
  for (int refine = 0; refine < 2; ++refine) {
    std::vector<Eigen::Vector3f> on_plane;
    on_plane.reserve(sample.size());
    const double t = refine == 0 ? threshold_m : threshold_m / 2;
    for (const auto& p : sample) {
      if (std::abs(n_cam.dot(p.cast<double>()) + d_cam) < t) on_plane.push_back(p);
    }
    if (refine == 1) *inliers = static_cast<int>(on_plane.size());
    Eigen::Vector3d n2;
    double d2;
    if (!FitPlane(on_plane, &n2, &d2)) break;
    n_cam = n2;
    d_cam = d2;
  }
  // "Up" is the side the camera is on: the camera looks down at the table.
  if (d_cam < 0) {
    n_cam = -n_cam;
    d_cam = -d_cam;
  }
  return {n_cam, d_cam};
}

// Labels -1 the points between min_height_m and max_height_m above the table that are
// neither flying pixels nor the robot's (self-filter), -2 the others; counts the valid
// points, flying pixels and self-filtered points into `result`.
void LabelPointsAbove(const Image& img, const Plane& table_cam,
                      const Eigen::Isometry3d& X_base_camera, const TabletopSegmenterParams& params,
                      const SelfFilter& self_filter, std::vector<int32_t>* label,
                      SegmentationResult* result) {
  const float* xyz = img.xyz;
  const int W = img.W, H = img.H;
  const size_t n = static_cast<size_t>(W) * H;
  label->assign(n, -2);
  const Eigen::Vector3f nf = table_cam.n.cast<float>();
  const float df = static_cast<float>(table_cam.d);
  const float h_lo = static_cast<float>(params.min_height_m);
  const float h_hi = static_cast<float>(params.max_height_m);
  const bool filter_robot = !self_filter.shapes().empty();
  int valid = 0, flying = 0;
  const float jump = static_cast<float>(params.flying_pixel_jump_m);
  for (size_t i = 0; i < n; ++i) {
    const float* p = xyz + 3 * i;
    if (!Valid(p)) continue;
    ++valid;
    const float h = nf.x() * p[0] + nf.y() * p[1] + nf.z() * p[2] + df;
    if (h < h_lo || h > h_hi) continue;
    if (IsFlyingPixel(xyz, i, W, H, jump)) {
      ++flying;
      continue;
    }
    if (filter_robot && self_filter.Contains(X_base_camera * Eigen::Vector3d(p[0], p[1], p[2]))) {
      ++result->self_filtered_points;
      continue;
    }
    (*label)[i] = -1;
  }
  result->valid_points = valid;
  result->flying_pixels = flying;
}

// The connected component of the unlabelled (-1) pixel `seed` over image neighbours
// closer than sqrt(tol2) in 3D, labelled `lab`; its members appended to `members`.
Cluster GrowCluster(const Image& img, size_t seed, int lab, float tol2, std::vector<int32_t>* label,
                    std::vector<int32_t>* stack, std::vector<int32_t>* members) {
  const float* xyz = img.xyz;
  const int W = img.W, H = img.H;
  Cluster c{members->size(), 0, false};
  stack->clear();
  stack->push_back(static_cast<int32_t>(seed));
  (*label)[seed] = lab;
  while (!stack->empty()) {
    const int32_t i = stack->back();
    stack->pop_back();
    members->push_back(i);
    const int u = i % W, v = i / W;
    if (u == 0 || v == 0 || u == W - 1 || v == H - 1) c.border = true;
    const float* p = xyz + 3 * static_cast<size_t>(i);
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
        const int32_t j = vv * W + uu;
        if ((*label)[j] != -1) continue;
        const float* q = xyz + 3 * static_cast<size_t>(j);
        const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        if (dx * dx + dy * dy + dz * dz > tol2) continue;
        (*label)[j] = lab;
        stack->push_back(j);
      }
    }
  }
  c.end = members->size();
  return c;
}

// Euclidean clustering as connected components of the image grid: in an organized
// cloud the neighbours within the tolerance are (nearly always) image neighbours, so
// no k-d tree is needed. Clusters outside [min, max]_cluster_points are dropped.
std::vector<Cluster> ClusterImageGrid(const Image& img, const TabletopSegmenterParams& params,
                                      std::vector<int32_t>* label, std::vector<int32_t>* stack,
                                      std::vector<int32_t>* members) {
  const size_t n = static_cast<size_t>(img.W) * img.H;
  const float tol2 = static_cast<float>(params.cluster_tolerance_m * params.cluster_tolerance_m);
  std::vector<Cluster> clusters;
  members->clear();
  int next_label = 0;
  for (size_t seed = 0; seed < n; ++seed) {
    if ((*label)[seed] != -1) continue;
    const Cluster c = GrowCluster(img, seed, next_label++, tol2, label, stack, members);
    const size_t size = c.end - c.begin;
    if (size < static_cast<size_t>(params.min_cluster_points) ||
        size > static_cast<size_t>(params.max_cluster_points)) {
      members->resize(c.begin);
      continue;
    }
    clusters.push_back(c);
  }
  return clusters;
}

TableFrame MakeTableFrame(const Plane& table_cam, const Eigen::Vector3d& n_base,
                          const Eigen::Matrix3d& R_bc) {
  TableFrame t;
  t.cam = table_cam;
  t.n_base = n_base;
  t.u_base = Eigen::Vector3d::UnitX();
  t.u_base -= t.u_base.dot(n_base) * n_base;
  if (t.u_base.norm() < 0.1) t.u_base = n_base.unitOrthogonal();
  t.u_base.normalize();
  t.v_base = n_base.cross(t.u_base);
  t.u_cam = R_bc.transpose() * t.u_base;
  t.v_cam = R_bc.transpose() * t.v_base;
  return t;
}

// Statistical outlier removal (section 3.3.1) on image neighbours: a flying pixel or
// speckle has few and distant neighbours in its own cluster. Fills `mean_dist` with each
// member's mean distance to its image neighbours in the cluster and returns the distance
// above which a member is an outlier; none when fewer than min_cluster_points members
// have the two neighbours a surface point has.
std::optional<float> OutlierCut(const Cluster& c, const Image& img,
                                const std::vector<int32_t>& label,
                                const std::vector<int32_t>& members,
                                const TabletopSegmenterParams& params,
                                std::vector<float>* mean_dist) {
  const float* xyz = img.xyz;
  const int W = img.W, H = img.H;
  const int lab = label[members[c.begin]];
  mean_dist->clear();
  double sum = 0, sum2 = 0;
  int counted = 0;
  for (size_t m = c.begin; m < c.end; ++m) {
    const int32_t i = members[m];
    const int u = i % W, v = i / W;
    const float* p = xyz + 3 * static_cast<size_t>(i);
    float acc = 0;
    int k = 0;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int uu = u + du, vv = v + dv;
        if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
        const int32_t j = vv * W + uu;
        if (label[j] != lab) continue;
        const float* q = xyz + 3 * static_cast<size_t>(j);
        acc += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                         (p[2] - q[2]) * (p[2] - q[2]));
        ++k;
      }
    }
    // Fewer than two neighbours: a speckle or a flying-pixel line, never a surface.
    const float md = k >= 2 ? acc / k : std::numeric_limits<float>::infinity();
    mean_dist->push_back(md);
    if (k >= 2) {
      sum += md;
      sum2 += md * md;
      ++counted;
    }
  }
  if (counted < params.min_cluster_points) return std::nullopt;
  const double mu = sum / counted;
  const double sigma = std::sqrt(std::max(0.0, sum2 / counted - mu * mu));
  return static_cast<float>(mu + params.outlier_stddev_mul * sigma);
}

// The footprint (u, v) on the table and the heights above it of the cluster's members
// whose mean neighbour distance is within `cut`.
void Footprint(const Cluster& c, const float* xyz, const std::vector<int32_t>& members,
               const std::vector<float>& mean_dist, float cut, const TableFrame& t,
               std::vector<Eigen::Vector2d>* footprint, std::vector<double>* heights) {
  footprint->clear();
  heights->clear();
  for (size_t m = c.begin; m < c.end; ++m) {
    if (mean_dist[m - c.begin] > cut) continue;
    const float* pf = xyz + 3 * static_cast<size_t>(members[m]);
    const Eigen::Vector3d p(pf[0], pf[1], pf[2]);
    footprint->emplace_back(p.dot(t.u_cam), p.dot(t.v_cam));
    heights->push_back(t.cam.n.dot(p) + t.cam.d);
  }
}

// The box's top and bottom above the table [m].
std::pair<double, double> TopAndBottom(const std::vector<double>& heights,
                                       const TabletopSegmenterParams& params) {
  // Robust top: a high quantile, so that noise on a flat top does not inflate h.
  std::vector<double> hs = heights;
  const size_t q = static_cast<size_t>(0.98 * (hs.size() - 1));
  std::nth_element(hs.begin(), hs.begin() + q, hs.end());
  const double top = hs[q];
  const double lowest = *std::min_element(heights.begin(), heights.end());
  // Resting objects lose their lowest centimetre to the height threshold: their box
  // stands on the table. A lifted object (held by the gripper) keeps its own bottom.
  // A round object's lowest visible point is well above its contact point (the
  // camera cannot see under its belly, up to ~20% of its height), so the gap allowed
  // grows with the visible height.
  const double bottom = lowest < params.resting_max_gap_m + 0.25 * (top - lowest) ? 0.0 : lowest;
  return {top, bottom};
}

// The camera sees the top and the near side but not the far side of a round object.
// Every catalog shape has a centrally symmetric footprint centred under its top
// region, so the far half is the near half mirrored through that centre: returns the
// hull of the footprint (sorted in place) and its point reflection, and the centre `c2d`.
std::vector<Eigen::Vector2d> MirroredFootprintHull(std::vector<Eigen::Vector2d>* footprint,
                                                   const std::vector<double>& heights, double top,
                                                   double top_band_m,
                                                   std::vector<Eigen::Vector2d>* hull_input,
                                                   Eigen::Vector2d* c2d) {
  hull_input->clear();
  for (size_t k = 0; k < footprint->size(); ++k) {
    if (heights[k] >= top - top_band_m) hull_input->push_back((*footprint)[k]);
  }
  const Eigen::Vector2d a0 = MinAreaRectAxis(ConvexHull(*hull_input));
  const Eigen::Vector2d b0(-a0.y(), a0.x());
  double tlo1 = 1e9, thi1 = -1e9, tlo2 = 1e9, thi2 = -1e9;
  for (const auto& p : *hull_input) {
    tlo1 = std::min(tlo1, p.dot(a0));
    thi1 = std::max(thi1, p.dot(a0));
    tlo2 = std::min(tlo2, p.dot(b0));
    thi2 = std::max(thi2, p.dot(b0));
  }
  *c2d = 0.5 * (tlo1 + thi1) * a0 + 0.5 * (tlo2 + thi2) * b0;
  *hull_input = ConvexHull(*footprint);
  const size_t hull_size = hull_input->size();
  for (size_t k = 0; k < hull_size; ++k) hull_input->push_back(2 * *c2d - (*hull_input)[k]);
  return ConvexHull(*hull_input);
}

// The oriented box of a cluster's footprint (sorted in place) and heights, two faces
// parallel to the table.
DetectedObject BoxOfFootprint(std::vector<Eigen::Vector2d>* footprint,
                              const std::vector<double>& heights, const TableFrame& t,
                              const Eigen::Isometry3d& X_base_camera,
                              const TabletopSegmenterParams& params,
                              std::vector<Eigen::Vector2d>* hull_input) {
  const auto [top, bottom] = TopAndBottom(heights, params);
  Eigen::Vector2d c2d;
  const std::vector<Eigen::Vector2d> hull =
      MirroredFootprintHull(footprint, heights, top, params.top_band_m, hull_input, &c2d);
  // A footprint that fills its minimum-area rectangle is a box's: keep that
  // rectangle. A round one (an ellipse fills pi/4) has a poorly defined minimum
  // rectangle; its principal axes of area are exact and stable.
  const Eigen::Vector2d rect_axis = MinAreaRectAxis(hull);
  const Eigen::Vector2d a1 =
      FillRatio(hull, rect_axis) > params.box_fill_ratio ? rect_axis : PrincipalAxis(hull);
  const Eigen::Vector2d a2(-a1.y(), a1.x());
  double e1 = 0, e2 = 0;
  for (const auto& p : hull) {
    e1 = std::max(e1, std::abs((p - c2d).dot(a1)));
    e2 = std::max(e2, std::abs((p - c2d).dot(a2)));
  }
  const double hc = 0.5 * (top + bottom);
  const Eigen::Vector3d center_cam =
      -t.cam.d * t.cam.n + c2d.x() * t.u_cam + c2d.y() * t.v_cam + hc * t.cam.n;
  Eigen::Matrix3d axes;
  axes.col(0) = a1.x() * t.u_base + a1.y() * t.v_base;
  axes.col(1) = a2.x() * t.u_base + a2.y() * t.v_base;
  axes.col(2) = t.n_base;
  DetectedObject obj;
  obj.box =
      MakeBoxFrame(X_base_camera * center_cam, axes, Eigen::Vector3d(2 * e1, 2 * e2, top - bottom),
                   t.n_base, Eigen::Vector3d::UnitX(), params.square_threshold_m);
  obj.point_count = static_cast<int>(footprint->size());
  return obj;
}

// A cluster's outlier removal, then its box; none when too few points remain.
std::optional<DetectedObject> ClusterBox(const Cluster& c, const Image& img,
                                         const std::vector<int32_t>& label,
                                         const std::vector<int32_t>& members, const TableFrame& t,
                                         const Eigen::Isometry3d& X_base_camera,
                                         const TabletopSegmenterParams& params, BoxScratch* s) {
  const std::optional<float> cut = OutlierCut(c, img, label, members, params, &s->mean_dist);
  if (!cut) return std::nullopt;
  Footprint(c, img.xyz, members, s->mean_dist, *cut, t, &s->footprint, &s->heights);
  if (s->footprint.size() < static_cast<size_t>(params.min_cluster_points)) return std::nullopt;
  return BoxOfFootprint(&s->footprint, s->heights, t, X_base_camera, params, &s->hull_input);
}

}  // namespace

TabletopSegmenter::TabletopSegmenter(TabletopSegmenterParams params)
    : params_(params), rng_state_(params.seed) {}

SegmentationResult TabletopSegmenter::Segment(const OrganizedCloud& cloud,
                                              const Eigen::Isometry3d& X_base_camera) {
  return Segment(cloud.xyz_m.data(), cloud.xyz_m.size(), cloud.width, cloud.height, X_base_camera);
}

SegmentationResult TabletopSegmenter::Segment(const float* xyz, size_t num_floats, uint32_t width,
                                              uint32_t height,
                                              const Eigen::Isometry3d& X_base_camera) {
  SegmentationResult result;
  const auto t0 = Clock::now();
  result.status = CloudError(xyz, num_floats, width, height);
  if (!result.status.empty()) return result;
  const Eigen::Matrix3d R_bc = X_base_camera.linear();
  const Eigen::Vector3d up_cam = R_bc.transpose() * Eigen::Vector3d::UnitZ();

  // 1. The table: RANSAC on a pixel-strided sample (section 3.3.1: dominant plane).
  SampleValidPoints(xyz, width, height, std::max(1, params_.plane_sample_stride_px), &sample_);
  if (sample_.size() < 30) {
    result.status = sample_.empty() ? "no valid points in the cloud"
                                    : "too few valid points in the cloud (" +
                                          std::to_string(sample_.size()) + " sampled)";
    result.timings.total_s = Seconds(t0, Clock::now());
    return result;
  }
  const PlaneHypothesis best = FindDominantPlane(sample_, up_cam, params_, &rng_state_);
  if (best.score < 0 || best.score < params_.min_plane_fraction * best.scored) {
    result.status = NoTablePlaneStatus(best, params_);
    result.timings.plane_s = Seconds(t0, Clock::now());
    result.timings.total_s = result.timings.plane_s;
    return result;
  }
  const Plane table_cam =
      RefinePlane(sample_, best, params_.plane_threshold_m, &result.table.inliers);
  result.table_found = true;
  result.table.normal_base = R_bc * table_cam.n;
  result.table.offset_m = table_cam.d - result.table.normal_base.dot(X_base_camera.translation());
  const auto t1 = Clock::now();
  result.timings.plane_s = Seconds(t0, t1);

  // 2. Points above the table, minus the robot (self-filter).
  const Image img{xyz, static_cast<int>(width), static_cast<int>(height)};
  LabelPointsAbove(img, table_cam, X_base_camera, params_, self_filter_, &label_, &result);
  const auto t2 = Clock::now();
  result.timings.above_s = Seconds(t1, t2);

  // 3. Euclidean clustering over the image grid.
  const std::vector<Cluster> clusters = ClusterImageGrid(img, params_, &label_, &stack_, &members_);
  const auto t3 = Clock::now();
  result.timings.cluster_s = Seconds(t2, t3);

  // 4. Per cluster: outlier removal, then the box.
  const TableFrame table = MakeTableFrame(table_cam, result.table.normal_base, R_bc);
  BoxScratch scratch;
  for (const Cluster& c : clusters) {
    if (c.border && !params_.keep_border_clusters) {
      ++result.border_clusters;
      continue;
    }
    const std::optional<DetectedObject> obj =
        ClusterBox(c, img, label_, members_, table, X_base_camera, params_, &scratch);
    if (obj) result.objects.push_back(*obj);
  }
  std::sort(result.objects.begin(), result.objects.end(),
            [](const DetectedObject& a, const DetectedObject& b) {
              return a.point_count > b.point_count;
            });
  const auto t4 = Clock::now();
  result.timings.boxes_s = Seconds(t3, t4);
  result.timings.total_s = Seconds(t0, t4);
  return result;
}

}  // namespace ssg::perception
