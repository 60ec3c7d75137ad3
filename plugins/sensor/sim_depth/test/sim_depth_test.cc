#include <gtest/gtest.h>

#include "ssg/test_support/plugin_test.h"
#include <unistd.h>

#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/msgs/types.h"
#include "ssg/perception/tabletop_segmenter.h"

namespace ssg {
namespace {

using test_support::TestDomain;

using test_support::UniqueTopic;

PluginLoader& Loader() {
  static PluginLoader* loader = [] {
    auto* l = new PluginLoader(std::vector<std::string>{});
    l->Load(SSG_SIM_DEPTH_PLUGIN);
    return l;
  }();
  return *loader;
}

// Keeps the first frames and the camera pose, then stops the process.
class Capture final : public Component {
 public:
  explicit Capture(int frames) : frames_(frames) {
    DeclareInput<ssg_msgs_PointCloud>(
        "cloud", Qos::Reliable(2), [this](const ssg_msgs_PointCloud& m, const SampleInfo&) {
          perception::OrganizedCloud c;
          c.width = m.width;
          c.height = m.height;
          c.xyz_m.assign(m.xyz_m._buffer, m.xyz_m._buffer + m.xyz_m._length);
          frame_id = m.header.frame_id;
          clouds.push_back(std::move(c));
          if (static_cast<int>(clouds.size()) == frames_ && have_pose) {
            RequestShutdown(0, "captured");
          }
        });
    DeclareInput<ssg_msgs_PoseStamped>(
        "camera_pose", Qos::Latched(), [this](const ssg_msgs_PoseStamped& m, const SampleInfo&) {
          const auto& p = m.pose;
          pose = perception::PoseFromXyzQuat(p.position_m.x, p.position_m.y, p.position_m.z,
                                             p.orientation.x, p.orientation.y, p.orientation.z,
                                             p.orientation.w);
          have_pose = true;
        });
  }
  std::vector<perception::OrganizedCloud> clouds;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool have_pose = false;
  std::string frame_id;

 private:
  int frames_;
};

Executor::Options Opts() {
  Executor::Options o;
  o.process_name = "test";
  o.domain_id = TestDomain();
  o.run_for_s = 20;
  return o;
}

// Tests the plugin end to end: Kinect-sized organized frames at the thesis camera pose,
// in which the segmenter finds the three objects of the scene.
TEST(SimDepthTest, PublishesOrganizedFramesAndTheThesisCameraPose) {
  Executor ex(Opts());
  auto cam = Loader().Find("ssg.sensor.sim_depth").factory();
  cam->mutable_parameters().Set("objects_file", std::string(SSG_THESIS_OBJECTS));
  cam->mutable_parameters().Set("scene_file", std::string(SSG_SCENES_DIR) + "/three_objects.yaml");
  cam->mutable_parameters().Set("seed", int64_t{3});
  cam->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  cam->FindPort("camera_pose")->set_topic(UniqueTopic("pose"));
  auto cap = std::make_unique<Capture>(2);
  cap->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  cap->FindPort("camera_pose")->set_topic(UniqueTopic("pose"));
  Capture* c = cap.get();
  ex.Add(std::move(cam), "camera", "ssg.sensor.sim_depth");
  ex.Add(std::move(cap), "capture", "test.capture");
  ASSERT_EQ(ex.Run(), 0);
  ASSERT_GE(c->clouds.size(), 2u);
  ASSERT_TRUE(c->have_pose);
  EXPECT_TRUE(c->pose.isApprox(perception::ThesisCameraPose(), 1e-9));
  EXPECT_EQ(c->frame_id, "camera_depth_optical_frame");
  const perception::OrganizedCloud& f = c->clouds[0];
  EXPECT_EQ(f.width, 512u);
  EXPECT_EQ(f.height, 424u);
  EXPECT_EQ(f.xyz_m.size(), 3u * 512 * 424);
  // Two frames differ by their noise.
  EXPECT_NE(0, std::memcmp(f.xyz_m.data(), c->clouds[1].xyz_m.data(), f.xyz_m.size() * 4));
  perception::TabletopSegmenter seg;
  EXPECT_EQ(seg.Segment(f, c->pose).objects.size(), 3u);
}

TEST(SimDepthTest, MissingSceneFileFailsConfigureWithTheFileName) {
  Executor ex(Opts());
  auto cam = Loader().Find("ssg.sensor.sim_depth").factory();
  cam->mutable_parameters().Set("objects_file", std::string(SSG_THESIS_OBJECTS));
  cam->mutable_parameters().Set("scene_file", std::string("/nonexistent/scene.yaml"));
  cam->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  cam->FindPort("camera_pose")->set_topic(UniqueTopic("pose"));
  ex.Add(std::move(cam), "camera", "ssg.sensor.sim_depth");
  EXPECT_EQ(ex.Run(), 1);
  ASSERT_EQ(ex.stats().size(), 1u);
  EXPECT_NE(ex.stats()[0].failure.find("/nonexistent/scene.yaml"), std::string::npos)
      << ex.stats()[0].failure;
}

}  // namespace
}  // namespace ssg
