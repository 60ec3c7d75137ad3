#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ssg/perception/box_frame.h"
#include "ssg/perception/depth_camera.h"
#include "ssg/perception/self_filter.h"

namespace ssg::perception {

/// Tuning of the TabletopSegmenter. Lengths in m.
struct TabletopSegmenterParams {
  int plane_iterations = 200;       ///< RANSAC hypotheses for the table
  int plane_sample_stride_px = 4;   ///< pixel stride of the RANSAC point sample
  double plane_threshold_m = 0.01;  ///< inlier distance to the plane
  /// Minimum share of the valid points sampled that must lie on the plane.
  double min_plane_fraction = 0.15;
  /// Largest tilt of the table normal from the base z axis [rad]; pi accepts any plane.
  double max_plane_tilt_rad = 0.5;
  double min_height_m = 0.012;  ///< points lower above the table are table
  double max_height_m = 0.6;    ///< points higher are not objects
  /// A pixel farther than this in depth from both neighbours on an image axis is a
  /// flying pixel (it straddles a depth edge) and is dropped.
  double flying_pixel_jump_m = 0.01;
  double cluster_tolerance_m = 0.015;  ///< image neighbours closer join one cluster
  int min_cluster_points = 60;
  int max_cluster_points = 200000;
  /// Per-cluster statistical outlier removal (section 3.3.1): drop points whose mean
  /// distance to their image neighbours exceeds mean + k * stddev over the cluster.
  double outlier_stddev_mul = 2.5;
  /// Box bottoms lower than this (plus a quarter of the visible height) above the
  /// table are put on the table (resting).
  double resting_max_gap_m = 0.03;
  double top_band_m = 0.005;  ///< depth of the top region that fixes the centre
  /// Footprints filling more of their minimum-area rectangle are boxes (that rectangle
  /// is kept); rounder ones take their principal axes of area.
  double box_fill_ratio = 0.9;
  double square_threshold_m = 0.01;  ///< section 3.3.1: below, the box axes are fixed
  /// Clusters touching the image border are cut by the field of view, so their box
  /// would be wrong: they are dropped (and counted) unless this is set.
  bool keep_border_clusters = false;
  uint64_t seed = 1;  ///< RANSAC sampling

  /// The fields a deployment sets (the others are tuned in docs/perception.md);
  /// min_height_m < max_height_m is the plugin's check.
  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("plane_threshold_m", &plane_threshold_m, {"m", 0.001, 0.1, "RANSAC inlier distance"});
    a->Visit("plane_iterations", &plane_iterations, {"", 10, 10000, "RANSAC hypotheses"});
    a->Visit("max_plane_tilt_rad", &max_plane_tilt_rad,
             {"rad", 0.0, 3.2, "largest tilt of the table normal from base z"});
    a->Visit("min_height_m", &min_height_m, {"m", 0.0, 0.2, "lower points belong to the table"});
    a->Visit("max_height_m", &max_height_m, {"m", 0.01, 5.0, "higher points are ignored"});
    a->Visit("cluster_tolerance_m", &cluster_tolerance_m,
             {"m", 0.001, 0.2, "neighbours closer than this join one cluster"});
    a->Visit("min_cluster_points", &min_cluster_points,
             {"", 1, 1000000, "smaller clusters are noise"});
    a->Visit("outlier_stddev_mul", &outlier_stddev_mul,
             {"", 0.1, 100.0, "per-cluster outlier cut: mean + k * stddev of neighbour distance"});
    a->Visit("square_threshold_m", &square_threshold_m,
             {"m", 0.0, 0.2, "in-plane sides closer than this use fixed axes (thesis 3.3.1)"});
    a->Visit("keep_border_clusters", &keep_border_clusters,
             {"also box clusters cut by the image border"});
  }
};

/// The table found in a frame.
struct TablePlane {
  Eigen::Vector3d normal_base = Eigen::Vector3d::UnitZ();  ///< unit, pointing up
  double offset_m = 0.0;  ///< plane: normal . p + offset = 0 (base frame)
  int inliers = 0;        ///< of the sampled points
};

/// One detected object: its box in the base frame and the cluster size.
struct DetectedObject {
  OrientedBox box;
  int point_count = 0;
};

/// Time spent per stage of the last Segment call [s].
struct SegmenterTimings {
  double plane_s = 0, above_s = 0, cluster_s = 0, boxes_s = 0, total_s = 0;
};

/// What Segment found. `status` is empty on success, otherwise why no object could be
/// found ("no valid points", "no table plane ..."); objects is then empty.
struct SegmentationResult {
  std::vector<DetectedObject> objects;
  TablePlane table;
  bool table_found = false;
  std::string status;
  int valid_points = 0;
  int self_filtered_points = 0;
  int flying_pixels = 0;    ///< above the table, dropped as flying pixels
  int border_clusters = 0;  ///< clusters dropped because they touch the image border
  SegmenterTimings timings;
};

/// Tabletop object segmentation (thesis sections 3.3.1 and 4.1) designed for an
/// organized depth frame: the table is the dominant plane by RANSAC on a pixel-strided
/// sample; points above it are clustered by connected components over the image grid
/// (neighbours closer than the tolerance in 3D) instead of a k-d tree; statistical
/// outlier removal runs per cluster on image neighbours instead of over the whole
/// cloud; each cluster gets an oriented box with two faces parallel to the table
/// (minimum-area rectangle of its footprint), completed by central symmetry about the
/// centre of its top region, because the camera never sees the far side.
class TabletopSegmenter {
 public:
  explicit TabletopSegmenter(TabletopSegmenterParams params = {});

  /// Segments `cloud` (camera frame) given the camera pose X_base_camera. Boxes are in
  /// the base frame. Never throws on bad data: an empty cloud, a buffer that is not
  /// 3 * width * height floats, an all-NaN cloud or one without a table plane returns
  /// no objects and a `status` that says why.
  SegmentationResult Segment(const OrganizedCloud& cloud, const Eigen::Isometry3d& X_base_camera);
  /// The same on a raw buffer of 3 * width * height floats.
  SegmentationResult Segment(const float* xyz_m, size_t num_floats, uint32_t width, uint32_t height,
                             const Eigen::Isometry3d& X_base_camera);

  /// The robot's current shapes; their points are removed before clustering.
  void set_robot_shapes(RobotShapes shapes) { self_filter_.set_shapes(std::move(shapes)); }
  void set_self_filter_padding(double padding_m) { self_filter_ = SelfFilter(padding_m); }
  const TabletopSegmenterParams& params() const { return params_; }

 private:
  TabletopSegmenterParams params_;
  SelfFilter self_filter_;
  // Scratch buffers reused between frames so a frame allocates nothing in steady state.
  std::vector<int32_t> label_;
  std::vector<int32_t> stack_;
  std::vector<int32_t> members_;
  std::vector<Eigen::Vector3f> sample_;
  uint64_t rng_state_;
};

}  // namespace ssg::perception
