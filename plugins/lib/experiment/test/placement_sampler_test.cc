#include "ssg/experiment/placement_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace ssg::experiment {
namespace {

perception::ObjectCatalog Thesis() { return perception::ObjectCatalog::Load(SSG_THESIS_CATALOG); }

TEST(PlacementSamplerTest, SameSeedSamePlacements) {
  const auto catalog = Thesis();
  PlacementSampler a(Region{}, 7), b(Region{}, 7);
  for (const char* name : {"cbox", "red_box", "candy_tube"}) {
    for (int t = 0; t < 3; ++t) {
      const Placement p = a.Sample(catalog.Get(name), t);
      const Placement q = b.Sample(catalog.Get(name), t);
      EXPECT_EQ(p.x_m, q.x_m);
      EXPECT_EQ(p.y_m, q.y_m);
      EXPECT_EQ(p.yaw_rad, q.yaw_rad);
      EXPECT_EQ(p.trial_seed, q.trial_seed);
      EXPECT_EQ(p.draws, q.draws);
    }
  }
}

TEST(PlacementSamplerTest, OtherSeedObjectOrTrialOtherDraws) {
  EXPECT_NE(UniformDraw(1, "cbox", 0, 1), UniformDraw(2, "cbox", 0, 1));
  EXPECT_NE(UniformDraw(1, "cbox", 0, 1), UniformDraw(1, "apple", 0, 1));
  EXPECT_NE(UniformDraw(1, "cbox", 0, 1), UniformDraw(1, "cbox", 1, 1));
  EXPECT_NE(UniformDraw(1, "cbox", 0, 1), UniformDraw(1, "cbox", 0, 2));
}

// Tests that draws fill [0, 1) evenly: 4000 of them, 10 bins, each within 20 % of 400
// (a binomial's 5 sigma is ~ 19 %).
TEST(PlacementSamplerTest, DrawsAreUniform) {
  int bins[10] = {0};
  for (int k = 0; k < 4000; ++k) {
    const double u = UniformDraw(3, "x", k % 7, k);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++bins[static_cast<int>(u * 10)];
  }
  for (int b : bins) EXPECT_NEAR(b, 400, 80);
}

TEST(PlacementSamplerTest, PlacementsLieInTheRegionAndAreReachable) {
  const auto catalog = Thesis();
  Region r;
  r.x_min_m = 0.65;
  r.x_max_m = 0.75;
  r.y_min_m = -0.1;
  r.y_max_m = 0.05;
  r.yaw_min_rad = 0.1;
  r.yaw_max_rad = 0.9;
  PlacementSampler s(r, 11);
  std::set<int64_t> seeds;
  for (const auto& o : catalog.objects()) {
    const Placement p = s.Sample(o, 0);
    ASSERT_TRUE(p.reachable) << o.name << ": " << p.why_not;
    EXPECT_GE(p.x_m, r.x_min_m);
    EXPECT_LE(p.x_m, r.x_max_m);
    EXPECT_GE(p.y_m, r.y_min_m);
    EXPECT_LE(p.y_m, r.y_max_m);
    EXPECT_GE(p.yaw_rad, r.yaw_min_rad);
    EXPECT_LE(p.yaw_rad, r.yaw_max_rad);
    EXPECT_GE(p.trial_seed, 0);
    EXPECT_LT(p.trial_seed, int64_t{1} << 30);
    EXPECT_EQ(p.config, PlacementSampler::SelectedConfig(o));
    EXPECT_TRUE(s.Reachable(o, p.x_m, p.y_m, p.yaw_rad, p.config)) << o.name;
    seeds.insert(p.trial_seed);
  }
  EXPECT_EQ(seeds.size(), catalog.objects().size());  // a fresh seed per trial
}

// Tests the rule on docs/sim.md's measured cases: C1 at x 0.6 m with yaw 0 has no IK
// (the lying water bottle, as ssg grasp found), (0.7, 0, 0.3) has; at the table's far
// end (x >= 1.1 m, turned across) the pre-grasp is out of reach, so a region there gives no placement.
TEST(PlacementSamplerTest, RejectsPlacementsWithoutAPreGrasp) {
  const auto catalog = Thesis();
  PlacementSampler s(Region{}, 1);
  std::string why;
  EXPECT_TRUE(s.Reachable(catalog.Get("water_bottle"), 0.7, 0.0, 0.3, "C1", &why)) << why;
  EXPECT_FALSE(s.Reachable(catalog.Get("water_bottle"), 0.6, 0.0, 0.0, "C1", &why));
  EXPECT_NE(why.find("no_ik"), std::string::npos) << why;
  Region far;
  far.x_min_m = 1.1;
  far.x_max_m = 1.2;
  far.y_min_m = -0.01;
  far.y_max_m = 0.01;
  far.yaw_min_rad = 1.4;
  far.yaw_max_rad = 1.57;
  PlacementSampler n(far, 1, 5);
  // Not the cube: its square footprint is also tried along its other axis, which
  // reaches it there from the side (docs/arm.md, "Square footprints").
  const Placement p = n.Sample(catalog.Get("water_bottle"), 0);
  EXPECT_FALSE(p.reachable);
  EXPECT_EQ(p.draws, 0);
  EXPECT_NE(p.why_not.find("unreachable"), std::string::npos) << p.why_not;
}

TEST(PlacementSamplerTest, SelectedConfigsAreTheThesisOnes) {
  const auto catalog = Thesis();
  EXPECT_EQ(PlacementSampler::SelectedConfig(catalog.Get("cbox")), "C1");
  EXPECT_EQ(PlacementSampler::SelectedConfig(catalog.Get("pasta_pack")), "C2");
  EXPECT_EQ(PlacementSampler::SelectedConfig(catalog.Get("red_box")), "C3");
}

TEST(PlacementSamplerTest, BadRegionsAreRefusedByName) {
  auto refused = [](Region r, const std::string& what) {
    try {
      ValidateRegion(r);
    } catch (const ExperimentError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  Region r;
  r.x_min_m = 0.8;
  r.x_max_m = 0.7;
  EXPECT_TRUE(refused(r, "x range"));
  r = Region{};
  r.y_max_m = 0.9;
  EXPECT_TRUE(refused(r, "y range"));
  r = Region{};
  r.yaw_min_rad = NAN;
  EXPECT_TRUE(refused(r, "yaw range"));
  r = Region{};
  r.yaw_min_rad = -4;
  r.yaw_max_rad = 4;
  EXPECT_TRUE(refused(r, "yaw range"));
  EXPECT_FALSE(refused(Region{}, ""));
}

}  // namespace
}  // namespace ssg::experiment
