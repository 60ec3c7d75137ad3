#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"
#include "ssg/perception/depth_camera.h"
#include "ssg/perception/ray_caster.h"

namespace ssg::sensor {

/// A simulated Kinect v2 (thesis appendix A.1) looking at a scene of catalog objects on
/// the table: ray casting plus the time-of-flight noise model of ssg::perception.
///
/// Output `cloud` (ssg::msgs::PointCloud): organized width x height cloud in the camera
/// optical frame (`frame_id`), NaN where there is no return.
/// Output `camera_pose` (ssg::msgs::PoseStamped, latched): X_base_camera, parent
/// `base_frame_id`, child `frame_id`, published once at activation.
/// Parameters: see README.md.
class SimDepthCamera final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kSensor;
  static constexpr const char* kDescription =
      "simulated Kinect v2 depth camera: ray-cast scene, ToF noise, organized cloud at 30 Hz";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    std::string objects_file;
    std::string scene_file;
    double rate_hz = 30.0;
    int64_t count = 0;
    perception::CameraIntrinsics camera;
    perception::TofNoiseModel noise;
    int64_t seed = 1;
    // X_base_camera in monogram notation; parameter names are lower case.
    std::array<double, 7> x_base_camera = perception::PoseToArray(perception::ThesisCameraPose());
    std::string frame_id = "camera_depth_optical_frame";
    std::string base_frame_id = "base";

    template <typename Archive>
    void Describe(Archive* a);
  };

  SimDepthCamera();
  void OnConfigure() override;
  void OnActivate() override;

 private:
  void Tick();

  Output<ssg_msgs_PointCloud>* cloud_out_;
  Output<ssg_msgs_PoseStamped>* pose_out_;
  std::unique_ptr<perception::DepthCamera> camera_;
  perception::AnalyticRayCaster caster_;
  Eigen::Isometry3d X_base_camera_ = Eigen::Isometry3d::Identity();
  perception::OrganizedCloud frame_;  // kept alive while DDS serialises it
  Params p_;
  int64_t sent_ = 0;
};

}  // namespace ssg::sensor
