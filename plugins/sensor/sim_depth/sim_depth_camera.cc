#include "sim_depth_camera.h"

#include "ssg/framework/registry.h"
#include "ssg/msgs/eigen.h"

namespace ssg::sensor {

namespace sp = ssg::perception;

template <typename Archive>
void SimDepthCamera::Params::Describe(Archive* a) {
  a->Visit("objects_file", &objects_file, {"object catalog (YAML, docs/formats.md)"});
  a->Visit("scene_file", &scene_file, {"scene: table and placed objects (YAML)"});
  a->Visit("rate_hz", &rate_hz, {"Hz", 0.1, 120.0, "frame rate"});
  a->Visit("count", &count,
           {"", 0, std::nullopt, "frames to publish, then stop publishing; 0 = forever"});
  a->Visit("", &camera);
  a->Visit("", &noise);
  a->Visit("seed", &seed, {"", 0, std::nullopt, "noise seed"});
  a->Visit("x_base_camera", &x_base_camera,
           CellQuantity({"m", std::nullopt, std::nullopt,
                         "camera pose in the base frame: x, y, z [m], qx, qy, qz, qw; default: "
                         "thesis calibration"}));
  a->Visit("frame_id", &frame_id, {"frame of the cloud"});
  a->Visit("base_frame_id", &base_frame_id, {"parent frame of camera_pose"});
}

SimDepthCamera::SimDepthCamera() {
  // Reliable with a short history: a 2.6 MB frame lost to best effort costs a whole
  // segmentation; a deployment may switch to Qos::Sensor().
  cloud_out_ = &DeclareOutput<ssg_msgs_PointCloud>("cloud", Qos::Reliable(2));
  pose_out_ = &DeclareOutput<ssg_msgs_PoseStamped>("camera_pose", Qos::Latched());
  DeclareParams("", &p_);
}

void SimDepthCamera::OnConfigure() {
  if (p_.objects_file.empty() || p_.scene_file.empty()) {
    throw ParameterError(
        "ssg.sensor.sim_depth: set 'objects_file' and 'scene_file' (e.g. "
        "data/objects/thesis.yaml and data/scenes/three_objects.yaml)");
  }
  // FormatError from these names the file, entry and field.
  const sp::ObjectCatalog catalog = sp::ObjectCatalog::Load(p_.objects_file);
  const sp::Scene scene = sp::Scene::Load(p_.scene_file, catalog);
  caster_ = sp::AnalyticRayCaster();
  caster_.AddScene(scene, catalog);
  const sp::CameraIntrinsics& k = p_.camera;
  if (k.min_range_m >= k.max_range_m) {
    throw ParameterError("ssg.sensor.sim_depth: min_range_m must be < max_range_m");
  }
  camera_ = std::make_unique<sp::DepthCamera>(k, p_.noise, static_cast<uint64_t>(p_.seed));
  X_base_camera_ = sp::PoseFromArray(p_.x_base_camera);
  Info("{} objects on the table, {}x{} px at {} Hz", scene.objects.size(), k.width, k.height,
       p_.rate_hz);
  DeclarePeriodic("render", p_.rate_hz, [this] { Tick(); });
}

void SimDepthCamera::OnActivate() {
  ssg_msgs_PoseStamped msg{};
  dds::Borrow(msg.header.frame_id, p_.base_frame_id);
  dds::Borrow(msg.child_frame_id, p_.frame_id);
  msg.pose = msgs::ToMsg(X_base_camera_);
  pose_out_->Publish(msg);
}

void SimDepthCamera::Tick() {
  if (p_.count > 0 && sent_ >= p_.count) return;
  // The scene is static here, so the world frame of the caster is the base frame.
  frame_ = camera_->Render(caster_, X_base_camera_);
  ssg_msgs_PointCloud msg{};
  dds::Borrow(msg.header.frame_id, p_.frame_id);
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
