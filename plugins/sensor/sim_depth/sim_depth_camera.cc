#include "sim_depth_camera.h"

#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"

namespace ssg::sensor {

namespace sp = ssg::perception;

SimDepthCamera::SimDepthCamera() {
  // Reliable with a short history: a 2.6 MB frame lost to best effort costs a whole
  // segmentation; a deployment may switch to Qos::Sensor().
  cloud_out_ = &DeclareOutput<ssg_msgs_PointCloud>("cloud", Qos::Reliable(2));
  pose_out_ = &DeclareOutput<ssg_msgs_PoseStamped>("camera_pose", Qos::Latched());
  const sp::CameraIntrinsics k;
  const sp::TofNoiseModel noise;
  DeclareString("objects_file", "", {}, "object catalog (YAML, docs/formats.md)");
  DeclareString("scene_file", "", {}, "scene: table and placed objects (YAML)");
  DeclareDouble("rate_hz", 30.0, 0.1, 120.0, "Hz", "frame rate");
  DeclareInt("count", 0, 0, std::nullopt, "",
             "frames to publish, then stop publishing; 0 = forever");
  DeclareInt("width", k.width, 8, 4096, "px", "image width");
  DeclareInt("height", k.height, 8, 4096, "px", "image height");
  DeclareDouble("fx", k.fx, 1.0, 10000.0, "px", "focal length along x");
  DeclareDouble("fy", k.fy, 1.0, 10000.0, "px", "focal length along y");
  DeclareDouble("cx", k.cx, -10000.0, 10000.0, "px", "principal point x");
  DeclareDouble("cy", k.cy, -10000.0, 10000.0, "px", "principal point y");
  DeclareDouble("min_range_m", k.min_range_m, 0.0, 100.0, "m", "nearest valid depth");
  DeclareDouble("max_range_m", k.max_range_m, 0.01, 100.0, "m", "farthest valid depth");
  DeclareBool("noise", true, "apply the time-of-flight noise model");
  DeclareDouble("sigma0_m", noise.sigma0_m, 0.0, 0.1, "m", "axial noise at 0.5 m, facing");
  DeclareDouble("flying_pixel_probability", noise.flying_pixel_probability, 0.0, 1.0, "",
                "chance that a depth-edge pixel mixes both depths");
  DeclareInt("seed", 1, 0, std::nullopt, "", "noise seed");
  ParamSpec pose;
  pose.type = ParamType::kDoubleList;
  pose.default_value = sp::PoseToVector(sp::ThesisCameraPose());
  pose.list_size = 7;
  pose.unit = "m";
  pose.description =
      "camera pose in the base frame: x, y, z [m], qx, qy, qz, qw; default: thesis calibration";
  // X_base_camera in monogram notation; parameter names are lower case.
  pose.name = "x_base_camera";
  DeclareParameter(pose);
  DeclareString("frame_id", "camera_depth_optical_frame", {}, "frame of the cloud");
  DeclareString("base_frame_id", "base", {}, "parent frame of camera_pose");
}

void SimDepthCamera::OnConfigure() {
  const auto& p = parameters();
  if (p.GetString("objects_file").empty() || p.GetString("scene_file").empty()) {
    throw ParameterError(
        "ssg.sensor.sim_depth: set 'objects_file' and 'scene_file' (e.g. "
        "data/objects/thesis.yaml and data/scenes/three_objects.yaml)");
  }
  // FormatError from these names the file, entry and field.
  const sp::ObjectCatalog catalog = sp::ObjectCatalog::Load(p.GetString("objects_file"));
  const sp::Scene scene = sp::Scene::Load(p.GetString("scene_file"), catalog);
  caster_ = sp::AnalyticRayCaster();
  caster_.AddScene(scene, catalog);
  sp::CameraIntrinsics k;
  k.width = static_cast<uint32_t>(p.GetInt("width"));
  k.height = static_cast<uint32_t>(p.GetInt("height"));
  k.fx = p.GetDouble("fx");
  k.fy = p.GetDouble("fy");
  k.cx = p.GetDouble("cx");
  k.cy = p.GetDouble("cy");
  k.min_range_m = p.GetDouble("min_range_m");
  k.max_range_m = p.GetDouble("max_range_m");
  if (k.min_range_m >= k.max_range_m) {
    throw ParameterError("ssg.sensor.sim_depth: min_range_m must be < max_range_m");
  }
  sp::TofNoiseModel noise;
  noise.enabled = p.GetBool("noise");
  noise.sigma0_m = p.GetDouble("sigma0_m");
  noise.flying_pixel_probability = p.GetDouble("flying_pixel_probability");
  camera_ = std::make_unique<sp::DepthCamera>(k, noise, static_cast<uint64_t>(p.GetInt("seed")));
  X_base_camera_ = sp::PoseFromVector(p.GetDoubleList("x_base_camera"));
  frame_id_ = p.GetString("frame_id");
  base_frame_id_ = p.GetString("base_frame_id");
  count_ = p.GetInt("count");
  Info("{} objects on the table, {}x{} px at {} Hz", scene.objects.size(), k.width, k.height,
       p.GetDouble("rate_hz"));
  DeclarePeriodic("render", p.GetDouble("rate_hz"), [this] { Tick(); });
}

void SimDepthCamera::OnActivate() {
  ssg_msgs_PoseStamped msg{};
  dds::Borrow(msg.header.frame_id, base_frame_id_);
  dds::Borrow(msg.child_frame_id, frame_id_);
  msg.pose = msgs::ToMsg(X_base_camera_);
  pose_out_->Publish(msg);
}

void SimDepthCamera::Tick() {
  if (count_ > 0 && sent_ >= count_) return;
  // The scene is static here, so the world frame of the caster is the base frame.
  frame_ = camera_->Render(caster_, X_base_camera_);
  ssg_msgs_PointCloud msg{};
  dds::Borrow(msg.header.frame_id, frame_id_);
  msg.width = frame_.width;
  msg.height = frame_.height;
  dds::Borrow(msg.xyz_m, frame_.xyz_m);
  cloud_out_->Publish(msg);
  ++sent_;
}

}  // namespace ssg::sensor

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::sensor::SimDepthCamera>("ssg.sensor.sim_depth");
}
