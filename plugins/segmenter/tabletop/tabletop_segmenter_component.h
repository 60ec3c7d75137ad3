#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"
#include "ssg/perception/tabletop_segmenter.h"

namespace ssg::segmenter {

/// Finds the objects on the table in each depth frame and publishes their oriented
/// boxes in the robot base frame (thesis sections 3.3.1 and 4.1; the algorithm is
/// ssg::perception::TabletopSegmenter).
///
/// Input `cloud` (ssg::msgs::PointCloud): organized cloud in the camera frame.
/// Input `camera_pose` (ssg::msgs::PoseStamped, latched): X_base_camera; until one
/// arrives the `x_base_camera` parameter is used.
/// Output `objects` (ssg::msgs::DetectedObjects): one box per object, frame
/// `base_frame_id`, the stamp of the cloud. Bad clouds (wrong size, empty) are logged
/// and skipped; a frame without a table or objects publishes an empty list.
/// Parameters: see README.md.
class TabletopSegmenterComponent final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kSegmenter;
  static constexpr const char* kDescription =
      "tabletop segmentation: RANSAC table, organized clustering, oriented boxes (thesis 3.3.1)";

  TabletopSegmenterComponent();
  void OnConfigure() override;
  void OnDeactivate() override;

 private:
  void OnCloud(const ssg_msgs_PointCloud& msg);
  void WarnOnce(const std::string& status);

  Output<ssg_msgs_DetectedObjects>* out_;
  std::unique_ptr<perception::TabletopSegmenter> segmenter_;
  Eigen::Isometry3d X_base_camera_ = Eigen::Isometry3d::Identity();
  std::string base_frame_id_;
  std::string last_status_;
  std::vector<ssg_msgs_OrientedBox> boxes_;
  uint64_t frames_ = 0, skipped_ = 0;
  double total_s_ = 0;
};

}  // namespace ssg::segmenter
