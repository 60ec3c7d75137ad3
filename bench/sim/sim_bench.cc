// Depth frames of the simulated cell, 512 x 424 at the thesis camera pose, ToF noise on
// (as ssg.sim.mujoco renders them): World::caster() (MuJoCo's mj_ray per pixel) as the
// baseline against MujocoSnapshotCaster (the geoms as closed-form shapes), in the same
// run; and World::RenderRgb (MuJoCo's OpenGL renderer through EGL).
// Run: build/bin/ssg_sim_bench  (figures in bench/sim/README.md)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "mujoco_snapshot_caster.h"
#include "ssg/perception/depth_camera.h"
#include "ssg/sim/render.h"
#include "ssg/sim/world.h"

namespace sp = ssg::perception;
using ssg::sim::World;

namespace {

// The plugin's default cell: thesis catalog, three objects, the arm at q_home, C1.
World& Cell() {
  static World* const world = [] {
    ssg::sim::WorldSpec spec;
    spec.catalog = sp::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
    spec.scene = sp::Scene::Load(SSG_THREE_OBJECTS, spec.catalog);
    spec.q_initial_rad << 0, 0, 0, -1.69, 0, 1.46, 0.76;
    auto* w = new World(spec);
    w->Step(50);
    return w;
  }();
  return *world;
}

// Times each iteration; reports the median as `median_ms` (Google Benchmark's own time
// is the mean).
class FrameTimer {
 public:
  explicit FrameTimer(benchmark::State& state) : state_(state) {}
  ~FrameTimer() {
    if (ms_.empty()) return;
    std::sort(ms_.begin(), ms_.end());
    state_.counters["median_ms"] = ms_[ms_.size() / 2];
  }
  template <typename F>
  void Time(F f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms_.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }

 private:
  benchmark::State& state_;
  std::vector<double> ms_;
};

void BM_DepthFrame_MjRay(benchmark::State& state) {
  World& world = Cell();
  sp::DepthCamera camera(sp::CameraIntrinsics{}, sp::TofNoiseModel{}, 1);
  FrameTimer timer(state);
  for (auto _ : state) {
    timer.Time(
        [&] { benchmark::DoNotOptimize(camera.Render(world.caster(), sp::ThesisCameraPose())); });
  }
}
BENCHMARK(BM_DepthFrame_MjRay)
    ->Name("BM_DepthFrame/mj_ray")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

// Snapshot of the live state then the frame: what the plugin does per frame (with the
// camera's origin as the viewpoint), and without the viewpoint's direction bins.
void BM_DepthFrame_Snapshot(benchmark::State& state, bool viewpoint) {
  World& world = Cell();
  sp::DepthCamera camera(sp::CameraIntrinsics{}, sp::TofNoiseModel{}, 1);
  ssg::sim::MujocoSnapshotCaster snapshot;
  const Eigen::Isometry3d X = sp::ThesisCameraPose();
  FrameTimer timer(state);
  for (auto _ : state) {
    timer.Time([&] {
      if (viewpoint) {
        snapshot.Update(world.raw_model(), world.raw_data(), X.translation());
      } else {
        snapshot.Update(world.raw_model(), world.raw_data());
      }
      benchmark::DoNotOptimize(camera.Render(snapshot, X));
    });
  }
  state.counters["shapes"] = static_cast<double>(snapshot.num_shapes());
}
BENCHMARK_CAPTURE(BM_DepthFrame_Snapshot, viewpoint, true)
    ->Name("BM_DepthFrame/snapshot")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DepthFrame_Snapshot, no_viewpoint, false)
    ->Name("BM_DepthFrame/snapshot_without_viewpoint")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

// The stand-alone sensor's scene (table and objects, no robot) in the analytic caster:
// the figure the issue quotes for ssg.sensor.sim_depth.
void BM_DepthFrame_SceneOnly(benchmark::State& state) {
  const sp::ObjectCatalog catalog = sp::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  const sp::Scene scene = sp::Scene::Load(SSG_THREE_OBJECTS, catalog);
  sp::AnalyticRayCaster caster;
  caster.AddScene(scene, catalog);
  sp::DepthCamera camera(sp::CameraIntrinsics{}, sp::TofNoiseModel{}, 1);
  FrameTimer timer(state);
  for (auto _ : state) {
    timer.Time([&] { benchmark::DoNotOptimize(camera.Render(caster, sp::ThesisCameraPose())); });
  }
}
BENCHMARK(BM_DepthFrame_SceneOnly)
    ->Name("BM_DepthFrame/analytic_scene_only")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

void BM_SnapshotUpdate(benchmark::State& state, bool viewpoint) {
  World& world = Cell();
  ssg::sim::MujocoSnapshotCaster snapshot;
  const Eigen::Vector3d eye = sp::ThesisCameraPose().translation();
  for (auto _ : state) {
    if (viewpoint) {
      snapshot.Update(world.raw_model(), world.raw_data(), eye);
    } else {
      snapshot.Update(world.raw_model(), world.raw_data());
    }
  }
}
BENCHMARK_CAPTURE(BM_SnapshotUpdate, viewpoint, true)
    ->Name("BM_SnapshotUpdate/viewpoint")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SnapshotUpdate, no_viewpoint, false)
    ->Name("BM_SnapshotUpdate/without_viewpoint")
    ->Unit(benchmark::kMicrosecond);

// 640 x 480 RGB of the cell; the first call (EGL display and context) is left out.
// `fresh_context`: MuJoCo's render context freed before every frame, as RenderRgb made
// it on every call before it kept it (the baseline); otherwise the kept one.
void BM_RenderRgb(benchmark::State& state, bool fresh_context) {
  World& world = Cell();
  const Eigen::Vector3d eye(1.6, -1.2, 0.9), target(0.6, 0.0, 0.1);
  try {
    world.RenderRgb(640, 480, eye, target);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  FrameTimer timer(state);
  for (auto _ : state) {
    if (fresh_context) ssg::sim::FreeRenderCache();
    timer.Time([&] { benchmark::DoNotOptimize(world.RenderRgb(640, 480, eye, target)); });
  }
}
BENCHMARK_CAPTURE(BM_RenderRgb, fresh, true)
    ->Name("BM_RenderRgb/640x480/context_per_call")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderRgb, kept, false)
    ->Name("BM_RenderRgb/640x480/context_kept")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
