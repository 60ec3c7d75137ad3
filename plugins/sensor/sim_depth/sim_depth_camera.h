#pragma once

#include <Eigen/Geometry>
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
  std::string frame_id_, base_frame_id_;
  int64_t count_ = 0, sent_ = 0;
};

}  // namespace ssg::sensor
