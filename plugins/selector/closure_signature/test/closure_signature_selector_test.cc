#include <gtest/gtest.h>

#include <cmath>

#include "../../common/selector_test_support.h"

namespace ssg::selector {
namespace {

using testing::Box;

constexpr char kId[] = "ssg.selector.closure_signature";

PluginLoader& Loader() { return test_support::LoaderFor(SSG_SELECTOR_PLUGIN); }

std::unique_ptr<Component> Make() { return test_support::MakePlugin(SSG_SELECTOR_PLUGIN, kId); }

TEST(ClosureSignatureSelectorPluginTest, IsAConfigSelectorWithAGrid) {
  EXPECT_EQ(Loader().Find(kId).kind, PluginKind::kConfigSelector);
  auto c = Make();
  EXPECT_EQ(c->parameters().GetInt("grid_left_steps"), 13);
  EXPECT_THROW(c->mutable_parameters().Set("grid_left_steps", int64_t{0}), ParameterError);
}

// Tests the plugin over DDS: a flat box is grasped from the top (approach along its
// x), a narrow tall one from the side (along y); a box no setting can grasp, a NaN
// box and an empty detection are logged and skipped.
TEST(ClosureSignatureSelectorPluginTest, PublishesFeasibleSettingsAndSkipsTheRest) {
  const auto got = testing::RunSelector(Make(), kId,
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
