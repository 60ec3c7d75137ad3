#include "selector_component.h"

#include <Eigen/Geometry>
#include <cmath>

#include "ssg/msgs/eigen.h"
#include "ssg/msgs/views.h"

namespace ssg::selector {

SelectorComponent::SelectorComponent() {
  DeclareInput<ssg_msgs_DetectedObjects>(
      "objects", Qos::Reliable(10),
      [this](const ssg_msgs_DetectedObjects& msg, const SampleInfo&) { OnObjects(msg); });
  out_ = &DeclareOutput<ssg_msgs_GraspConfiguration>("config", Qos::Reliable(10));
}

void SelectorComponent::OnConfigure() {
  try {
    selector_ = MakeSelector();
  } catch (const hand::HandError& e) {
    throw Error(std::string("cannot build the configuration selector: ") + e.what());
  }
}

void SelectorComponent::OnObjects(const ssg_msgs_DetectedObjects& msg) {
  const auto objects = msgs::View(msg.objects);
  if (objects.empty()) {
    Warn("detection seq {} has no objects: nothing to select", msg.header.seq);
    return;
  }
  const std::string frame = msgs::Text(msg.header.frame_id);
  for (const ssg_msgs_OrientedBox& obj : objects) {
    const Eigen::Quaterniond quat = msgs::ToEigen(obj.pose.orientation);
    const Eigen::Vector3d centre = msgs::ToEigen(obj.pose.position_m);
    if (!centre.allFinite() || !quat.coeffs().allFinite() || quat.norm() < 1e-6) {
      Warn("object {} of detection seq {}: pose is not finite or its quaternion is zero; skipped",
           obj.id, msg.header.seq);
      continue;
    }
    hand::Selection s;
    try {
      s = selector_->Select({obj.w_m, obj.l_m, obj.h_m});
    } catch (const hand::HandError& e) {
      Warn("object {} of detection seq {}: {}; skipped", obj.id, msg.header.seq, e.what());
      continue;
    }
    // The hand frame {H} at the grasp, in the detection's frame: y along the approach,
    // z the box's z (the table normal), origin where {H} is when the CM sits at
    // s.cm_in_hand_m (before the tilt α).
    const Eigen::Matrix3d R_box = quat.normalized().toRotationMatrix();
    const Eigen::Vector3d y = R_box * s.approach_axis_object;
    const Eigen::Vector3d z = R_box.col(2);
    Eigen::Matrix3d R_hand;
    R_hand << y.cross(z), y, z;
    const Eigen::Vector3d origin = centre - R_hand * s.cm_in_hand_m;
    const std::string name = s.config;
    ssg_msgs_GraspConfiguration out{};
    out.header.stamp_ns = msg.header.stamp_ns;
    dds::Borrow(out.header.frame_id, frame);
    out.object_id = obj.id;
    dds::Borrow(out.name, name);
    out.theta_left_rad = s.setting.theta_left_rad;
    out.theta_right_rad = s.setting.theta_right_rad;
    out.closure_direction = msgs::ToMsg(R_hand * s.closure_direction);
    out.closure_point_m = msgs::ToMsg(origin + R_hand * s.closure_point_m);
    out.approach_axis = msgs::ToMsg(y);
    out.alignment_angle_rad = s.alpha_rad;
    out_->Publish(out);
  }
}

}  // namespace ssg::selector
