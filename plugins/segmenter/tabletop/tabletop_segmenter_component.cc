#include "tabletop_segmenter_component.h"

#include <array>
#include <cmath>
#include <limits>

#include "arm_robot_shapes.h"
#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"

namespace ssg::segmenter {

namespace sp = ssg::perception;

TabletopSegmenterComponent::TabletopSegmenterComponent() {
  out_ = &DeclareOutput<ssg_msgs_DetectedObjects>("objects", Qos::Reliable(10));
  DeclareInput<ssg_msgs_PointCloud>(
      "cloud", Qos::Reliable(2),
      [this](const ssg_msgs_PointCloud& m, const SampleInfo&) { OnCloud(m); });
  // Optional: without it the x_base_camera parameter is the camera pose.
  DeclareOptionalInput<ssg_msgs_PoseStamped>(
      "camera_pose", Qos::Latched(), [this](const ssg_msgs_PoseStamped& m, const SampleInfo&) {
        const auto& p = m.pose;
        X_base_camera_ =
            sp::PoseFromXyzQuat(p.position_m.x, p.position_m.y, p.position_m.z, p.orientation.x,
                                p.orientation.y, p.orientation.z, p.orientation.w);
      });
  // Optional: without a joint state the static self-filter shapes are used.
  DeclareOptionalInput<ssg_msgs_JointState>(
      "joint_states", Qos::Sensor(),
      [this](const ssg_msgs_JointState& m, const SampleInfo& info) { OnJointState(m, info); });
  const sp::TabletopSegmenterParams d;
  DeclareDoubleList("x_base_camera", sp::PoseToVector(sp::ThesisCameraPose()), 7, "m",
                    "camera pose in the base frame until camera_pose arrives: x, y, z "
                    "[m], qx, qy, qz, qw; default: thesis calibration");
  DeclareString("base_frame_id", "base", {}, "frame of the published boxes");
  DeclareDouble("plane_threshold_m", d.plane_threshold_m, 0.001, 0.1, "m",
                "RANSAC inlier distance");
  DeclareInt("plane_iterations", d.plane_iterations, 10, 10000, "", "RANSAC hypotheses");
  DeclareDouble("max_plane_tilt_rad", d.max_plane_tilt_rad, 0.0, 3.2, "rad",
                "largest tilt of the table normal from base z");
  DeclareDouble("min_height_m", d.min_height_m, 0.0, 0.2, "m", "lower points belong to the table");
  DeclareDouble("max_height_m", d.max_height_m, 0.01, 5.0, "m", "higher points are ignored");
  DeclareDouble("cluster_tolerance_m", d.cluster_tolerance_m, 0.001, 0.2, "m",
                "neighbours closer than this join one cluster");
  DeclareInt("min_cluster_points", d.min_cluster_points, 1, 1000000, "",
             "smaller clusters are noise");
  DeclareDouble("outlier_stddev_mul", d.outlier_stddev_mul, 0.1, 100.0, "",
                "per-cluster outlier cut: mean + k * stddev of neighbour distance");
  DeclareDouble("square_threshold_m", d.square_threshold_m, 0.0, 0.2, "m",
                "in-plane sides closer than this use fixed axes (thesis 3.3.1)");
  DeclareBool("keep_border_clusters", d.keep_border_clusters,
              "also box clusters cut by the image border");
  DeclareDouble("self_filter_padding_m", 0.01, 0.0, 0.2, "m", "inflation of the robot shapes");
  DeclareDoubleList("self_filter_capsules", {}, std::nullopt, "m",
                    "robot capsules in the base frame, 7 numbers each: ax, ay, az, bx, "
                    "by, bz, radius");
  DeclareDoubleList("self_filter_boxes", {}, std::nullopt, "m",
                    "robot boxes in the base frame, 10 numbers each: x, y, z, qx, qy, "
                    "qz, qw, half sides hx, hy, hz");
  DeclareDouble("joint_state_timeout_s", 0.2, 0.001, 10.0, "s",
                "a joint state farther than this from a cloud's stamp is stale: the static "
                "self-filter shapes are used instead");
  DeclareString("urdf_file", "", {}, "robot model; empty = the installed iiwa7_ssg.urdf");
}

void TabletopSegmenterComponent::OnConfigure() {
  const auto& p = parameters();
  sp::TabletopSegmenterParams s;
  s.plane_threshold_m = p.GetDouble("plane_threshold_m");
  s.plane_iterations = static_cast<int>(p.GetInt("plane_iterations"));
  s.max_plane_tilt_rad = p.GetDouble("max_plane_tilt_rad");
  s.min_height_m = p.GetDouble("min_height_m");
  s.max_height_m = p.GetDouble("max_height_m");
  s.cluster_tolerance_m = p.GetDouble("cluster_tolerance_m");
  s.min_cluster_points = static_cast<int>(p.GetInt("min_cluster_points"));
  s.outlier_stddev_mul = p.GetDouble("outlier_stddev_mul");
  s.square_threshold_m = p.GetDouble("square_threshold_m");
  s.keep_border_clusters = p.GetBool("keep_border_clusters");
  if (s.min_height_m >= s.max_height_m) {
    throw ParameterError("min_height_m must be < max_height_m");
  }
  segmenter_ = std::make_unique<sp::TabletopSegmenter>(s);
  segmenter_->set_self_filter_padding(p.GetDouble("self_filter_padding_m"));
  sp::RobotShapes shapes;
  const auto& caps = p.GetDoubleList("self_filter_capsules");
  if (caps.size() % 7 != 0) {
    throw ParameterError("self_filter_capsules: " + std::to_string(caps.size()) +
                         " numbers, expected a multiple of 7 (ax, ay, az, bx, by, bz, radius)");
  }
  for (size_t i = 0; i < caps.size(); i += 7) {
    shapes.capsules.push_back({{caps[i], caps[i + 1], caps[i + 2]},
                               {caps[i + 3], caps[i + 4], caps[i + 5]},
                               caps[i + 6]});
  }
  const auto& boxes = p.GetDoubleList("self_filter_boxes");
  if (boxes.size() % 10 != 0) {
    throw ParameterError(
        "self_filter_boxes: " + std::to_string(boxes.size()) +
        " numbers, expected a multiple of 10 (x, y, z, qx, qy, qz, qw, hx, hy, hz)");
  }
  for (size_t i = 0; i < boxes.size(); i += 10) {
    sp::BoxShape b;
    b.X_base_box = sp::PoseFromXyzQuat(boxes[i], boxes[i + 1], boxes[i + 2], boxes[i + 3],
                                       boxes[i + 4], boxes[i + 5], boxes[i + 6]);
    b.half_sides_m = {boxes[i + 7], boxes[i + 8], boxes[i + 9]};
    shapes.boxes.push_back(b);
  }
  static_shapes_ = std::move(shapes);
  segmenter_->set_robot_shapes(static_shapes_);
  const std::string urdf = p.GetString("urdf_file");
  arm_model_ = std::make_unique<arm::RobotModel>(
      urdf.empty() ? arm::RobotModel::LoadDefault() : arm::RobotModel::FromUrdfFile(urdf));
  joint_state_timeout_ns_ = static_cast<int64_t>(p.GetDouble("joint_state_timeout_s") * 1e9);
  have_q_ = false;
  shape_source_ = ShapeSource::kUnset;
  joint_state_problems_.clear();
  X_base_camera_ = sp::PoseFromVector(p.GetDoubleList("x_base_camera"));
  base_frame_id_ = p.GetString("base_frame_id");
}

void TabletopSegmenterComponent::WarnOnce(const std::string& status) {
  // A camera streams the same problem 30 times a second: say it when it changes.
  if (status != last_status_) {
    if (!status.empty()) Warn("{}", status);
    last_status_ = status;
  }
}

void TabletopSegmenterComponent::OnJointState(const ssg_msgs_JointState& msg,
                                              const SampleInfo& info) {
  std::string problem;
  arm::JointVector q = arm::JointVector::Constant(std::numeric_limits<double>::quiet_NaN());
  std::array<bool, arm::kNumJoints> named{};
  if (msg.position_rad._length != arm::kNumJoints) {
    problem = std::to_string(msg.position_rad._length) + " positions, expected " +
              std::to_string(arm::kNumJoints);
  } else if (msg.name._length != 0 && msg.name._length != arm::kNumJoints) {
    problem = std::to_string(msg.name._length) + " names, expected none or " +
              std::to_string(arm::kNumJoints);
  } else {
    for (int i = 0; i < arm::kNumJoints && problem.empty(); ++i) {
      // Named positions may come in any order (ROS drivers do not promise the URDF's);
      // unnamed ones are taken in the model's joint order, as the planner takes them.
      int j = i;
      if (msg.name._length != 0) {
        const std::string name = msg.name._buffer[i] ? msg.name._buffer[i] : "";
        j = -1;
        for (int k = 0; k < arm::kNumJoints; ++k)
          if (arm_model_->joints()[k].name == name) j = k;
        if (j < 0) {
          problem = "unknown joint '" + name + "'";
        } else if (named[j]) {
          problem = "joint '" + name + "' named twice";
        } else {
          named[j] = true;
        }
      }
      if (problem.empty()) q[j] = msg.position_rad._buffer[i];
    }
    // Limits are not checked: a measured position a hair past a limit is still where
    // the arm is, and its geometry is what must be removed.
    if (problem.empty() && !q.allFinite()) problem = "a position is not finite";
  }
  if (!problem.empty()) {
    ++joint_states_ignored_;
    // A driver repeats a bad message at its full rate: say each problem once.
    if (joint_state_problems_.insert(problem).second) Warn("ignoring joint state: {}", problem);
    return;
  }
  q_ = q;
  q_stamp_ns_ = msg.header.stamp_ns != 0 ? msg.header.stamp_ns : info.receive_clock_ns;
  have_q_ = true;
}

void TabletopSegmenterComponent::UpdateRobotShapes(int64_t cloud_stamp_ns) {
  // The robot must be removed where it was when the frame was exposed, so the joint
  // state is compared with the cloud's stamp, not with the time it is processed.
  const bool fresh = have_q_ && std::abs(static_cast<double>(cloud_stamp_ns - q_stamp_ns_)) <=
                                    static_cast<double>(joint_state_timeout_ns_);
  const ShapeSource source = fresh     ? ShapeSource::kJointState
                             : have_q_ ? ShapeSource::kStaticStale
                                       : ShapeSource::kStaticMissing;
  if (fresh) {
    segmenter_->set_robot_shapes(CalcArmRobotShapes(*arm_model_, q_));
    ++frames_with_joint_state_;
  } else if (shape_source_ == ShapeSource::kJointState || shape_source_ == ShapeSource::kUnset) {
    segmenter_->set_robot_shapes(static_shapes_);
  }
  if (source != shape_source_) {
    const size_t n = static_shapes_.capsules.size() + static_shapes_.boxes.size();
    if (source == ShapeSource::kJointState) {
      Info("self-filter: following the joint state");
    } else if (source == ShapeSource::kStaticMissing) {
      Warn("self-filter: no valid joint state yet, using the {} static shapes", n);
    } else {
      Warn(
          "self-filter: joint state {:.3f} s from the cloud (timeout {:.3f} s), using the {} "
          "static shapes",
          1e-9 * static_cast<double>(cloud_stamp_ns - q_stamp_ns_),
          1e-9 * static_cast<double>(joint_state_timeout_ns_), n);
    }
    shape_source_ = source;
  }
}

void TabletopSegmenterComponent::OnCloud(const ssg_msgs_PointCloud& msg) {
  UpdateRobotShapes(msg.header.stamp_ns != 0 ? msg.header.stamp_ns : NowNs());
  const sp::SegmentationResult r = segmenter_->Segment(msg.xyz_m._buffer, msg.xyz_m._length,
                                                       msg.width, msg.height, X_base_camera_);
  const bool malformed =
      !r.table_found && (r.status.rfind("malformed", 0) == 0 || r.status.rfind("empty", 0) == 0);
  WarnOnce(r.status.empty() ? "" : "frame " + std::to_string(msg.header.seq) + ": " + r.status);
  if (malformed) {
    ++skipped_;
    return;
  }
  ++frames_;
  total_s_ += r.timings.total_s;
  boxes_.clear();
  for (size_t i = 0; i < r.objects.size(); ++i) {
    const auto& o = r.objects[i];
    ssg_msgs_OrientedBox b{};
    b.id = static_cast<uint32_t>(i);
    b.pose = msgs::ToMsg(o.box.pose);
    b.w_m = o.box.w_m;
    b.l_m = o.box.l_m;
    b.h_m = o.box.h_m;
    b.point_count = static_cast<uint32_t>(o.point_count);
    boxes_.push_back(b);
  }
  ssg_msgs_DetectedObjects out{};
  out.header.stamp_ns = msg.header.stamp_ns;
  dds::Borrow(out.header.frame_id, base_frame_id_);
  dds::Borrow(out.objects, boxes_);
  out_->Publish(out);
}

void TabletopSegmenterComponent::OnDeactivate() {
  Info(
      "segmented {} frames ({} skipped as malformed), {:.2f} ms a frame on average; {} "
      "self-filtered at the joint state, {} joint states ignored",
      frames_, skipped_, frames_ ? 1e3 * total_s_ / frames_ : 0.0, frames_with_joint_state_,
      joint_states_ignored_);
}

}  // namespace ssg::segmenter

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::segmenter::TabletopSegmenterComponent>("ssg.segmenter.tabletop");
}
