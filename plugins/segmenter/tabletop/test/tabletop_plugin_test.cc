#include <gtest/gtest.h>

#include "ssg/test_support/plugin_test.h"
#include <unistd.h>

#include <limits>

#include "ssg/framework/executor.h"
#include "ssg/framework/plugin_loader.h"
#include "ssg/msgs/types.h"
#include "detections_collector.h"

namespace ssg {
namespace {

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

// Tests the pipeline camera -> segmenter: the three objects of the scene arrive as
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

// Publishes one malformed cloud (size mismatch), one empty cloud and one all-NaN
// cloud once the segmenter listens.
class BadSource final : public Component {
 public:
  BadSource() {
    out_ = &DeclareOutput<ssg_msgs_PointCloud>("cloud", Qos::Reliable(10));
    DeclarePeriodic("tick", 20.0, [this] { Tick(); });
    nan_.assign(3 * 64 * 48, std::numeric_limits<float>::quiet_NaN());
  }

 private:
  void Tick() {
    if (out_->matched_readers() == 0 || step_ > 2) return;
    ssg_msgs_PointCloud m{};
    if (step_ == 0) {  // width * height * 3 != length
      m.width = 64;
      m.height = 48;
      dds::Borrow(m.xyz_m, nan_.data(), 100);
    } else if (step_ == 1) {  // empty
      m.width = 0;
      m.height = 0;
    } else {  // all NaN
      m.width = 64;
      m.height = 48;
      dds::Borrow(m.xyz_m, nan_);
    }
    out_->Publish(m);
    ++step_;
  }
  Output<ssg_msgs_PointCloud>* out_;
  std::vector<float> nan_;
  int step_ = 0;
};

// Tests that bad clouds on the bus neither crash the segmenter nor produce boxes: the
// malformed and empty ones are skipped, the all-NaN one yields an empty detection.
TEST(TabletopPluginTest, BadCloudsAreLoggedAndSkipped) {
  Executor::Options o;
  o.domain_id = TestDomain();
  o.run_for_s = 10;
  Executor ex(o);
  auto col = std::make_unique<Collector>(1);
  col->FindPort("objects")->set_topic(UniqueTopic("objects"));
  Collector* c = col.get();
  auto seg = MakeSegmenter();
  auto bad = std::make_unique<BadSource>();
  bad->FindPort("cloud")->set_topic(UniqueTopic("cloud"));
  ex.Add(std::move(col), "collector", "test.collector");
  ex.Add(std::move(seg), "segmenter", "ssg.segmenter.tabletop");
  ex.Add(std::move(bad), "bad", "test.bad");
  EXPECT_EQ(ex.Run(), 0);
  for (const auto& st : ex.stats()) EXPECT_FALSE(st.failed) << st.name << ": " << st.failure;
  ASSERT_EQ(c->messages.size(), 1u);
  EXPECT_TRUE(c->messages[0].empty());
}

TEST(TabletopPluginTest, BadSelfFilterListIsRefusedAtConfigure) {
  Executor::Options o;
  o.domain_id = TestDomain();
  o.run_for_s = 2;
  Executor ex(o);
  auto seg = MakeSegmenter();
  seg->mutable_parameters().Set("self_filter_capsules", std::vector<double>{1, 2, 3});
  ex.Add(std::move(seg), "segmenter", "ssg.segmenter.tabletop");
  EXPECT_EQ(ex.Run(), 1);
  EXPECT_NE(ex.stats()[0].failure.find("multiple of 7"), std::string::npos)
      << ex.stats()[0].failure;
}

}  // namespace
}  // namespace ssg
