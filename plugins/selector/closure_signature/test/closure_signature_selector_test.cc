#include <gtest/gtest.h>

#include <cmath>

#include "../../common/selector_test_support.h"

namespace ssg::selector {
namespace {

using testing::Box;

PluginLoader& Loader() {
  static PluginLoader* loader = [] {
    auto* l = new PluginLoader(std::vector<std::string>{});
    l->Load(SSG_SELECTOR_PLUGIN);
    return l;
  }();
  return *loader;
}

std::unique_ptr<Component> Make() {
  return Loader().Find("ssg.selector.closure_signature").factory();
}

TEST(ClosureSignatureSelectorPluginTest, IsAConfigSelectorWithAGrid) {
  EXPECT_EQ(Loader().Find("ssg.selector.closure_signature").kind, PluginKind::kConfigSelector);
  auto c = Make();
  EXPECT_EQ(c->parameters().GetInt("grid_left_steps"), 13);
  EXPECT_THROW(c->mutable_parameters().Set("grid_left_steps", int64_t{0}), ParameterError);
}

// Tests the plugin over DDS: a flat box is grasped from the top (approach along its
// x), a narrow tall one from the side (along y); a box no setting can grasp, a NaN
// box and an empty detection are logged and skipped.
TEST(ClosureSignatureSelectorPluginTest, PublishesFeasibleSettingsAndSkipsTheRest) {
  const auto got = testing::RunSelector(Make(), "ssg.selector.closure_signature",
                                        {{},
                                         {Box(1, 0.05, 0.15, 0.03), Box(2, 0.6, 0.6, 0.6),
                                          Box(3, std::nan(""), 0.1, 0.1), Box(4, 0.03, 0.03, 0.2)}},
                                        2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].object_id, 1u);
  EXPECT_NEAR(got[0].approach_axis.x, 1.0, 1e-12);
  EXPECT_EQ(got[1].object_id, 4u);
  EXPECT_NEAR(got[1].approach_axis.y, 1.0, 1e-12);
  EXPECT_LE(std::abs(got[1].alpha_rad), M_PI / 2);
}

}  // namespace
}  // namespace ssg::selector
