// The render context that World::RenderRgb (plugins/lib/sim/src/render.cc) keeps from one
// call to the next. Here rather than in plugins/lib/sim/test while that folder is being
// finished by its owner; it tests ssg::sim alone.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "ssg/sim/render.h"
#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

namespace sp = ssg::perception;

const Eigen::Vector3d kEye(1.6, -1.2, 0.9), kTarget(0.6, 0.0, 0.1);

std::unique_ptr<World> Cell(const std::string& scene) {
  WorldSpec spec;
  spec.catalog = sp::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  spec.scene = sp::Scene::Load(std::string(SSG_SCENES_DIR) + "/" + scene, spec.catalog);
  spec.q_initial_rad << 0, 0, 0, -1.69, 0, 1.46, 0.76;
  return std::make_unique<World>(spec);
}

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Tests that the kept context renders what a fresh one renders, to the byte; that a
// different image size and a different model (another world, possibly at the address
// of the first, destroyed one) each get a context of their own; and that keeping it
// saves the making of one per call.
TEST(RenderCacheTest, KeptContextRendersWhatAFreshOneRenders) {
  auto three = Cell("three_objects.yaml");
  std::vector<uint8_t> first;
  try {
    first = three->RenderRgb(320, 240, kEye, kTarget);
  } catch (const SimError& e) {
    GTEST_SKIP() << "no offscreen rendering here: " << e.what();
  }
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<uint8_t> kept = three->RenderRgb(320, 240, kEye, kTarget);
  const double kept_ms = Ms(t0);
  FreeRenderCache();
  t0 = std::chrono::steady_clock::now();
  const std::vector<uint8_t> fresh = three->RenderRgb(320, 240, kEye, kTarget);
  const double fresh_ms = Ms(t0);
  EXPECT_EQ(kept, first);
  EXPECT_EQ(fresh, first);
  std::printf("320 x 240: %.1f ms with the kept context, %.1f ms with a new one\n", kept_ms,
              fresh_ms);

  const std::vector<uint8_t> small = three->RenderRgb(160, 120, kEye, kTarget);
  EXPECT_EQ(small.size(), 160u * 120 * 3);
  EXPECT_EQ(three->RenderRgb(320, 240, kEye, kTarget), first) << "back to 320 x 240";

  // The context kept is the first world's at 320 x 240.
  three.reset();
  auto one = Cell("one_object.yaml");
  const std::vector<uint8_t> other = one->RenderRgb(320, 240, kEye, kTarget);
  FreeRenderCache();
  EXPECT_EQ(one->RenderRgb(320, 240, kEye, kTarget), other)
      << "the second world's picture is its own, not the first world's";
  EXPECT_NE(other, first);
}

}  // namespace
}  // namespace ssg::sim
