// Linear vs Ceres affine fits (thesis section 3.2), and the selectors per detected
// object: the closure-signature search over the finger-setting grid (target < 5 ms on
// one core) against the thesis's rule as the baseline.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "ssg/hand/closure_signature.h"
#include "ssg/hand/config_selector.h"

namespace ssg::hand {
namespace {

struct Data {
  Points p_i, p_f;
};

// n points, a stretch-and-rotation map, 1 mm noise, 5% outliers of 5 cm; seeded.
Data MakeData(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::normal_distribution<double> noise(0.0, 0.001);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Matrix3d A = Eigen::Vector3d(0.7, 1.0, 1.2).asDiagonal() * R;
  Data d;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d q = A * p + Eigen::Vector3d(0.01, 0.02, 0.0);
    q += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (k % 20 == 3) q += Eigen::Vector3d(0.05, -0.05, 0.05);
    d.p_i.push_back(p);
    d.p_f.push_back(q);
  }
  return d;
}

void BM_FitLinear(benchmark::State& state) {
  const Data d = MakeData(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(FitAffineLinear(d.p_i, d.p_f));
}
BENCHMARK(BM_FitLinear)->Arg(8)->Arg(60);

void BM_FitCeresRobust(benchmark::State& state) {
  const Data d = MakeData(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(FitAffineRobust(d.p_i, d.p_f));
}
BENCHMARK(BM_FitCeresRobust)->Arg(8)->Arg(60)->Unit(benchmark::kMicrosecond);

void BM_FitCeresStructured(benchmark::State& state) {
  const Data d = MakeData(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(FitAffineStructured(d.p_i, d.p_f));
}
BENCHMARK(BM_FitCeresStructured)->Arg(8)->Arg(60)->Unit(benchmark::kMicrosecond);

void BM_ClosureSignatureOfC1(benchmark::State& state) {
  const HandModel model;
  const auto c1 = *FindConfiguration("C1");
  for (auto _ : state) {
    benchmark::DoNotOptimize(ComputeClosureSignature(model, c1.setting, c1.reference_points));
  }
}
BENCHMARK(BM_ClosureSignatureOfC1)->Unit(benchmark::kMicrosecond);

const BoxSize kBoxes[] = {{0.075, 0.075, 0.063}, {0.057, 0.126, 0.159}, {0.036, 0.036, 0.228}};

// Baseline: the thesis's rule, per object.
void BM_SelectThesisRule(benchmark::State& state) {
  const ThesisSelector sel(HandModel{}, Thresholds{});
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sel.Select(kBoxes[i++ % 3]));
}
BENCHMARK(BM_SelectThesisRule);

// Per object: feasibility and Q_DC of every candidate (the CS are precomputed).
void BM_SelectClosureSignatureGrid(benchmark::State& state) {
  SettingGrid grid;
  grid.left_steps = grid.right_steps = static_cast<int>(state.range(0));
  const ClosureSignatureSelector sel(HandModel{}, grid, 0.025);  // the plugin default
  size_t i = 0;
  for (auto _ : state) {
    try {
      benchmark::DoNotOptimize(sel.Select(kBoxes[i++ % 3]));
    } catch (const HandError&) {
    }
  }
  state.counters["candidates"] = static_cast<double>(sel.candidate_count());
}
BENCHMARK(BM_SelectClosureSignatureGrid)->Arg(13)->Arg(25)->Unit(benchmark::kMillisecond);

// Start-up: the CS of every candidate, once per process.
void BM_BuildClosureSignatureSelector(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(ClosureSignatureSelector(HandModel{}, SettingGrid{}));
}
BENCHMARK(BM_BuildClosureSignatureSelector)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ssg::hand

BENCHMARK_MAIN();
