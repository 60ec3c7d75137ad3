#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"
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
/// Input `joint_states` (ssg::msgs::JointState, optional): the arm's 7 joint positions,
/// by name in any order (or unnamed in the model's order); a malformed one is ignored.
/// While the last valid one is within `joint_state_timeout_s` of a cloud's stamp, the
/// self-filter removes the arm's links and the gripper at that joint state (ssg::arm's
/// kinematics and collision geometry); otherwise it falls back to the static
/// `self_filter_capsules` / `self_filter_boxes`.
/// Output `objects` (ssg::msgs::DetectedObjects): one box per object, frame
/// `base_frame_id`, the stamp of the cloud. Bad clouds (wrong size, empty) are logged
/// and skipped; a frame without a table or objects publishes an empty list.
/// Parameters: see README.md.
class TabletopSegmenterComponent final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kSegmenter;
  static constexpr const char* kDescription =
      "tabletop segmentation: RANSAC table, organized clustering, oriented boxes (thesis 3.3.1)";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    // X_base_camera in monogram notation; parameter names are lower case.
    std::array<double, 7> x_base_camera = perception::PoseToArray(perception::ThesisCameraPose());
    std::string base_frame_id = "base";
    perception::TabletopSegmenterParams segmenter;
    double self_filter_padding_m = 0.01;
    std::vector<double> self_filter_capsules;  // 7 numbers each
    std::vector<double> self_filter_boxes;     // 10 numbers each
    double joint_state_timeout_s = 0.2;
    std::string urdf_file;

    template <typename Archive>
    void Describe(Archive* a);
  };

  TabletopSegmenterComponent();
  void OnConfigure() override;
  void OnDeactivate() override;

 private:
  void OnCloud(const ssg_msgs_PointCloud& msg);
  void OnJointState(const ssg_msgs_JointState& msg, const SampleInfo& info);
  // Hands the segmenter the robot's shapes for a cloud stamped `cloud_stamp_ns`.
  void UpdateRobotShapes(int64_t cloud_stamp_ns);
  void WarnOnce(const std::string& status);

  // Which shapes the self-filter uses; logged when it changes, not every frame.
  enum class ShapeSource { kUnset, kJointState, kStaticMissing, kStaticStale };

  Output<ssg_msgs_DetectedObjects>* out_;
  Params p_;
  std::unique_ptr<perception::TabletopSegmenter> segmenter_;
  std::unique_ptr<arm::RobotModel> arm_model_;
  perception::RobotShapes static_shapes_;
  std::vector<std::string> joint_names_;  // the model's, the order of q_
  arm::JointVector q_ = arm::JointVector::Zero();
  int64_t q_stamp_ns_ = 0;
  bool have_q_ = false;
  int64_t joint_state_timeout_ns_ = 0;
  ShapeSource shape_source_ = ShapeSource::kUnset;
  std::set<std::string> joint_state_problems_;  // already logged
  Eigen::Isometry3d X_base_camera_ = Eigen::Isometry3d::Identity();
  std::string last_status_;
  std::vector<ssg_msgs_OrientedBox> boxes_;
  uint64_t frames_ = 0, skipped_ = 0;
  uint64_t frames_with_joint_state_ = 0, joint_states_ignored_ = 0;
  double total_s_ = 0;
};

}  // namespace ssg::segmenter
