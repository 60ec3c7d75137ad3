#include <gtest/gtest.h>

#include <cmath>

#include "../../common/selector_test_support.h"

namespace ssg::selector {
namespace {

using ::ssg::test_support::ComponentHarness;
using testing::Box;

constexpr char kId[] = "ssg.selector.thesis";

PluginLoader& Loader() { return test_support::LoaderFor(SSG_SELECTOR_PLUGIN); }

std::unique_ptr<Component> Make() { return test_support::MakePlugin(SSG_SELECTOR_PLUGIN, kId); }

TEST(ThesisSelectorPluginTest, IsAConfigSelectorWithDocumentedParameters) {
  const auto& d = Loader().Find(kId);
  EXPECT_EQ(d.kind, PluginKind::kConfigSelector);
  auto c = Make();
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("h_thold_m"), 0.097);
  EXPECT_DOUBLE_EQ(c->parameters().GetDouble("l_thold_m"), 0.116);
  EXPECT_THROW(c->mutable_parameters().Set("h_thold_m", -1.0), ParameterError);
  EXPECT_THROW(c->mutable_parameters().Set("thresholds", std::string("magic")), ParameterError);
  EXPECT_EQ(c->parameters().GetString("force_config"), "none");
  EXPECT_THROW(c->mutable_parameters().Set("force_config", std::string("C4")), ParameterError);
}

// Tests section 5.1's swap: with force_config C2 the Red Box (C3 by the rule) and the
// Apple (C1) both get C2, approached along their y as C2 is.
TEST(ThesisSelectorPluginTest, ForcedConfigurationGoesToEveryObject) {
  ComponentHarness h(SSG_SELECTOR_PLUGIN, kId);
  h.parameters().Set("force_config", std::string("C2"));
  const auto got =
      testing::RunInHarness(h, {{Box(1, 0.075, 0.075, 0.063), Box(3, 0.057, 0.126, 0.159)}});
  ASSERT_EQ(got.size(), 2u);
  for (const auto& g : got) {
    EXPECT_EQ(g.name, "C2") << g.object_id;
    EXPECT_NEAR(g.theta_left_rad, 3 * M_PI / 4, 1e-12);
    EXPECT_NEAR(g.theta_right_rad, -M_PI / 4, 1e-12);
    EXPECT_NEAR(g.approach_axis.y, 1.0, 1e-12);
  }
}

// Tests the plugin over DDS: the Apple gets C1 approached along its x, the Red Box C3
// approached along its y; the NaN box, the w > l box and the empty detection are
// logged and skipped without stopping the process.
TEST(ThesisSelectorPluginTest, PublishesTheThesisConfigurationsAndSkipsBadObjects) {
  const auto got =
      testing::RunSelector(Make(), kId,
                           {{},
                            {Box(1, 0.075, 0.075, 0.063), Box(2, std::nan(""), 0.1, 0.1),
                             Box(3, 0.057, 0.126, 0.159), Box(4, 0.2, 0.1, 0.1)}},
                           2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].object_id, 1u);
  EXPECT_EQ(got[0].name, "C1");
  EXPECT_EQ(got[0].frame_id, "base");
  EXPECT_NEAR(got[0].approach_axis.x, 1.0, 1e-12);
  EXPECT_NEAR(got[0].theta_left_rad, 0.0, 1e-12);
  EXPECT_EQ(got[1].object_id, 3u);
  EXPECT_EQ(got[1].name, "C3");
  EXPECT_NEAR(got[1].theta_left_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(got[1].theta_right_rad, -M_PI / 2, 1e-12);
  EXPECT_NEAR(got[1].approach_axis.y, 1.0, 1e-12);
  const auto& v = got[1].closure_direction;
  EXPECT_NEAR(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z), 1.0, 1e-12);
}

TEST(ThesisSelectorPluginTest, DerivedThresholdsComeFromTheHandModel) {
  ComponentHarness h(SSG_SELECTOR_PLUGIN, kId);
  h.parameters().Set("thresholds", std::string("derived"));
  // h = 0.09 m is below the thesis's 9.7 cm (C1) but above the model's derived 6.8 cm
  // (docs/hand.md), so the derived thresholds send it to a side configuration.
  const auto got = testing::RunInHarness(h, {{Box(7, 0.05, 0.2, 0.09)}});
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NE(got[0].name, "C1");
}

}  // namespace
}  // namespace ssg::selector
