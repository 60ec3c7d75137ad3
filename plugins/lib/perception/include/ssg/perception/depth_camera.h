#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "ssg/param_fields.h"
#include "ssg/perception/ray_caster.h"

namespace ssg::perception {

/// An organized point cloud in camera image order: xyz_m has 3 * width * height
/// floats, NaN for pixels without a valid return (the layout of ssg::msgs::PointCloud).
struct OrganizedCloud {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<float> xyz_m;

  size_t size() const { return static_cast<size_t>(width) * height; }
  Eigen::Vector3f point(size_t i) const {
    return Eigen::Vector3f(xyz_m[3 * i], xyz_m[3 * i + 1], xyz_m[3 * i + 2]);
  }
};

/// Pinhole intrinsics of the depth (IR) camera; defaults are a Kinect v2 (thesis A.1:
/// 512 x 424 px, 70 x 60 deg field of view, 0.5-4.5 m). Optical frame: x right, y down,
/// z forward.
struct CameraIntrinsics {
  uint32_t width = 512;
  uint32_t height = 424;
  double fx = 365.5;  ///< [px]
  double fy = 365.5;  ///< [px]
  double cx = 254.9;  ///< [px]
  double cy = 205.4;  ///< [px]
  double min_range_m = 0.5;
  double max_range_m = 4.5;

  /// The names every camera plugin declares (the simulated Kinect, the simulator's
  /// camera); the image's are the cell's, which a deployment sets once for all of
  /// them. min_range_m < max_range_m is the plugin's check.
  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("width", &width, CellQuantity({"px", 8, 4096, "image width"}));
    a->Visit("height", &height, CellQuantity({"px", 8, 4096, "image height"}));
    a->Visit("fx", &fx, CellQuantity({"px", 1.0, 10000.0, "focal length along x"}));
    a->Visit("fy", &fy, CellQuantity({"px", 1.0, 10000.0, "focal length along y"}));
    a->Visit("cx", &cx, CellQuantity({"px", -10000.0, 10000.0, "principal point x"}));
    a->Visit("cy", &cy, CellQuantity({"px", -10000.0, 10000.0, "principal point y"}));
    a->Visit("min_range_m", &min_range_m, {"m", 0.0, 100.0, "nearest valid depth"});
    a->Visit("max_range_m", &max_range_m, {"m", 0.01, 100.0, "farthest valid depth"});
  }
};

/// Time-of-flight noise of a Kinect v2 (docs/perception.md). Axial noise follows the
/// form of Nguyen et al. 2012, magnitudes in the range Fankhauser et al. 2015 report for
/// the Kinect v2 (plausible values, not a calibration):
/// sigma_z = sigma0 + k_d (z - 0.5)^2 + k_theta theta^2 / (pi/2 - theta)^2 [m], z the depth
/// [m], theta the incidence angle [rad]; plus flying pixels and grazing dropouts.
struct TofNoiseModel {
  bool enabled = true;
  double sigma0_m = 0.0012;               ///< [m] axial standard deviation at 0.5 m, facing
  double sigma_dist_m_per_m2 = 0.0015;    ///< [m/m^2] growth with (z - 0.5 m)^2
  double sigma_angle_m = 0.0002;          ///< [m] incidence-angle term coefficient
  double grazing_start_rad = 1.22;        ///< [rad] returns start to drop beyond 70 deg
  double grazing_max_rad = 1.45;          ///< [rad] no return beyond 83 deg incidence
  double flying_pixel_jump_m = 0.03;      ///< [m] depth step that makes an edge
  double flying_pixel_probability = 0.4;  ///< of an edge pixel mixing both depths

  /// The fields a deployment sets; the other coefficients are the model's
  /// (docs/perception.md).
  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("noise", &enabled, {"apply the time-of-flight noise model"});
    a->Visit("sigma0_m", &sigma0_m, {"m", 0.0, 0.1, "axial noise at 0.5 m, facing"});
    a->Visit("flying_pixel_probability", &flying_pixel_probability,
             {"", 0.0, 1.0, "chance that a depth-edge pixel mixes both depths"});
  }
};

/// A simulated depth camera: one ray per pixel against a RayCaster, then the ToF
/// noise model, seeded so a frame is reproducible.
class DepthCamera {
 public:
  DepthCamera(const CameraIntrinsics& intrinsics, const TofNoiseModel& noise, uint64_t seed);

  /// Renders one frame seen from X_world_camera (optical frame). The cloud is in the
  /// camera frame. Successive calls draw new noise from the camera's generator.
  OrganizedCloud Render(const RayCaster& caster, const Eigen::Isometry3d& X_world_camera);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  CameraIntrinsics intrinsics_;
  TofNoiseModel noise_;
  uint64_t state_;
};

/// Axial noise standard deviation [m] of a ToF return at depth z_m, incidence theta_rad.
double TofAxialSigma(const TofNoiseModel& noise, double z_m, double theta_rad);

/// A rigid transform from a position [m] and a unit quaternion (x, y, z, w); the
/// quaternion is normalised. Throws std::invalid_argument on a zero quaternion.
Eigen::Isometry3d PoseFromXyzQuat(double x, double y, double z, double qx, double qy, double qz,
                                  double qw);
/// The same from a 7-vector [x, y, z, qx, qy, qz, qw].
Eigen::Isometry3d PoseFromVector(const std::vector<double>& xyz_quat);
/// [x, y, z, qx, qy, qz, qw] of a rigid transform.
std::vector<double> PoseToVector(const Eigen::Isometry3d& pose);
/// The same as a fixed-size array: the value of a pose parameter (x_base_camera).
std::array<double, 7> PoseToArray(const Eigen::Isometry3d& pose);
/// The transform of such an array (the quaternion normalised; see PoseFromXyzQuat).
Eigen::Isometry3d PoseFromArray(const std::array<double, 7>& xyz_quat);

/// X_base_camera of the thesis calibration (section 3.3.1). The thesis gives two
/// transforms, "camera -> marker" (0.9428, -0.1776, 0.7059 m; q = 0.6952, 0.4838,
/// -0.3324, -0.4154) and "marker -> base" (-0.478, 0.014, 0.045 m). Read as
/// X_marker_camera and X_marker_base (tf's parent->child convention), they put the
/// camera 1.42 m in front of the base, 0.66 m up, opposite the robot and tilted down at
/// the table; every other reading puts it behind the robot or looking sideways
/// (checked in camera_pose_test).
Eigen::Isometry3d ThesisCameraPose();

}  // namespace ssg::perception
