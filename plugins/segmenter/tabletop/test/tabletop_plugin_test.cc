// The segmenter loaded from its real .so. All but one test run it in a ComponentHarness
// (no DDS domain, no executor thread); SegmentsTheSimulatedSceneIntoBoxesInTheBaseFrame
// runs the simulated camera and the segmenter over DDS, every port on the bus.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "detections_collector.h"
#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/component_harness.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg {
namespace {

using test_support::ComponentHarness;
using test_support::TestDomain;
using test_support::UniqueTopic;

std::unique_ptr<Component> Make(const std::string& id) {
  static PluginLoader* loader = [] {
    auto* l = new PluginLoader(std::vector<std::string>{});
    l->Load(SSG_TABLETOP_PLUGIN);
    l->Load(SSG_SIM_DEPTH_PLUGIN);
    return l;
  }();
  return loader->Find(id).factory();
}

// The segmenter plugin on this test's own topics.
std::unique_ptr<Component> MakeSegmenter() {
  auto seg = Make("ssg.segmenter.tabletop");
  seg->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  seg->FindPort("camera_pose")->set_topic(UniqueTopic("pose"));
  seg->FindPort("objects")->set_topic(UniqueTopic("objects"));
  return seg;
}

using tabletop_test::Box;
using tabletop_test::Collector;
using tabletop_test::ToBoxes;

// Tests the pipeline camera -> segmenter over DDS: the three objects of the scene arrive as
// boxes in the base frame with their catalog heights.
TEST(TabletopPluginTest, SegmentsTheSimulatedSceneIntoBoxesInTheBaseFrame) {
  Executor::Options o;
  o.domain_id = TestDomain();
  o.run_for_s = 20;
  Executor ex(o);
  auto col = std::make_unique<Collector>(2);
  col->FindPort("objects")->set_topic(UniqueTopic("objects"));
  Collector* c = col.get();
  auto seg = MakeSegmenter();
  auto cam = Make("ssg.sensor.sim_depth");
  cam->mutable_parameters().Set("objects_file", std::string(SSG_THESIS_OBJECTS));
  cam->mutable_parameters().Set("scene_file", std::string(SSG_SCENES_DIR) + "/three_objects.yaml");
  cam->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  cam->FindPort("camera_pose")->set_topic(UniqueTopic("pose"));
  ex.Add(std::move(col), "collector", "test.collector");
  ex.Add(std::move(seg), "segmenter", "ssg.segmenter.tabletop");
  ex.Add(std::move(cam), "camera", "ssg.sensor.sim_depth");
  ASSERT_EQ(ex.Run(), 0);
  ASSERT_GE(c->messages.size(), 2u);
  EXPECT_EQ(c->frame_id, "base");
  const std::vector<Box>& boxes = c->messages.back();
  ASSERT_EQ(boxes.size(), 3u);
  // three_objects.yaml: box (h 0.051) at 0.75, -0.2; water_bottle (h 0.072) at 0.6, 0.15;
  // red_box (h 0.159) at 0.85, 0.1.
  const Box truth[] = {{0.75, -0.2, 0, 0, 0, 0.051, 0},
                       {0.6, 0.15, 0, 0, 0, 0.072, 0},
                       {0.85, 0.1, 0, 0, 0, 0.159, 0}};
  for (const Box& t : truth) {
    int found = 0;
    for (const Box& b : boxes) {
      if (std::hypot(b.x - t.x, b.y - t.y) < 0.01) {
        ++found;
        EXPECT_NEAR(b.h, t.h, 0.01);
        EXPECT_NEAR(b.z, -0.02 + t.h / 2, 0.01);
        EXPECT_GT(b.points, 100u);
      }
    }
    EXPECT_EQ(found, 1) << t.x << ", " << t.y;
  }
}

// The three bad clouds of BadCloudsAreLoggedAndSkipped, in the order fed.
struct BadClouds {
  BadClouds() : nan(3 * 64 * 48, std::numeric_limits<float>::quiet_NaN()) {
    malformed.width = 64;  // width * height * 3 != length
    malformed.height = 48;
    dds::Borrow(malformed.xyz_m, nan.data(), 100);
    all_nan.width = 64;
    all_nan.height = 48;
    dds::Borrow(all_nan.xyz_m, nan);
  }
  std::vector<float> nan;
  ssg_msgs_PointCloud malformed{};
  ssg_msgs_PointCloud empty{};
  ssg_msgs_PointCloud all_nan{};
};

// Tests that bad clouds neither crash the segmenter nor produce boxes: the malformed
// and empty ones are skipped (nothing published), the all-NaN one yields one empty
// detection.
TEST(TabletopPluginTest, BadCloudsAreLoggedAndSkipped) {
  ComponentHarness h(SSG_TABLETOP_PLUGIN, "ssg.segmenter.tabletop");
  std::vector<std::vector<Box>> messages;
  h.OnOutput<ssg_msgs_DetectedObjects>(
      "objects", [&](const ssg_msgs_DetectedObjects& m) { messages.push_back(ToBoxes(m)); });
  h.Start();
  const BadClouds bad;
  EXPECT_NO_THROW(h.Feed("cloud", bad.malformed));
  EXPECT_NO_THROW(h.Feed("cloud", bad.empty));
  EXPECT_TRUE(messages.empty());
  EXPECT_NO_THROW(h.Feed("cloud", bad.all_nan));
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_TRUE(messages[0].empty());
  EXPECT_FALSE(h.shutdown_requested());
}

TEST(TabletopPluginTest, BadSelfFilterListIsRefusedAtConfigure) {
  ComponentHarness h(SSG_TABLETOP_PLUGIN, "ssg.segmenter.tabletop");
  h.parameters().Set("self_filter_capsules", std::vector<double>{1, 2, 3});
  try {
    h.Start();
    FAIL() << "configured with 3 capsule numbers";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("multiple of 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ssg
