// Home -> pre-grasp planning over seeded object poses on the table (issue 5), ssg::arm's
// setup against OMPL RRTConnect with its default settings and plain FCL, same scenes,
// same goals, same run. See README.md for the command and the figures.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "ssg/arm/grasp_planning.h"

namespace ssg::arm {
namespace {

struct Problem {
  std::vector<ObjectBox> objects;  // [0] is the target
  std::string config;
  JointVector goal;
};

struct Setup {
  RobotModel model = RobotModel::FromUrdfFile(SSG_ARM_BENCH_URDF);
  std::vector<Problem> problems;
  int poses = 0;
  int unreachable = 0;  // pose x configuration without a collision-free pre-grasp
  int no_ik = 0, in_collision = 0, out_of_reach = 0, opposite = 0;
};

int g_poses = 120;
uint32_t g_seed = 1;
double g_range_rad = 0.0;  // ours only; 0 = OMPL's default

// Objects spread over the table in front of the robot: x 0.45..0.85 m, y -0.35..0.35 m,
// any yaw, thesis-like sizes; one or two other objects as obstacles, 0.2 m away at least.
const Setup& GetSetup() {
  static Setup* s = [] {
    auto* s = new Setup;
    std::mt19937 rng(g_seed);
    std::uniform_real_distribution<double> ux(0.45, 0.85), uy(-0.35, 0.35), uyaw(-M_PI, M_PI);
    std::uniform_real_distribution<double> uw(0.04, 0.08), uh(0.03, 0.16), u01(0, 1);
    auto random_object = [&](double x, double y) {
      const double w = uw(rng);
      const double l = w + u01(rng) * (0.16 - w);
      return ObjectOnTable(x, y, uyaw(rng), w, l, uh(rng));
    };
    CollisionWorld world(s->model);
    for (int p = 0; p < g_poses; ++p) {
      std::vector<ObjectBox> objects{random_object(ux(rng), uy(rng))};
      const int others = 1 + static_cast<int>(u01(rng) * 2);
      while (static_cast<int>(objects.size()) < 1 + others) {
        const double x = ux(rng), y = uy(rng);
        if ((Eigen::Vector2d(x, y) - objects[0].X_base_object.translation().head<2>()).norm() > 0.2)
          objects.push_back(random_object(x, y));
      }
      ++s->poses;
      for (const char* config : {"C1", "C2", "C3"}) {
        world.SetEnvironment(MakeScene({}, objects, 0));
        const PreGraspResult g =
            SolvePreGrasp(s->model, ApproachAxisForConfig(config), objects[0],
                          [&](const JointVector& q) { return world.IsCollisionFree(q); });
        if (!g.success) {
          ++s->unreachable;
          s->no_ik += g.failure == PreGraspFailure::kNoIk;
          s->in_collision += g.failure == PreGraspFailure::kInCollision;
          s->out_of_reach += g.failure == PreGraspFailure::kUnreachable;
          continue;
        }
        s->opposite += g.side == ApproachSide::kOpposite;
        s->problems.push_back({objects, config, g.q});
      }
    }
    return s;
  }();
  return *s;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

PlannerOptions OursOptions() {
  PlannerOptions o;
  o.range_rad = g_range_rad;
  return o;
}

// OMPL's defaults: RRTConnect's range 20% of the extent, no straight-line attempt,
// SimpleSetup::simplifySolution()'s full simplification; FCL narrow phase on every pair.
// The collision-check resolution is ours (0.01 rad): OMPL's default 1% of the extent is
// 0.14 rad here, up to ~10 cm at the gripper, which would not be a comparable safety.
PlannerOptions BaselineOptions() {
  PlannerOptions o;
  o.try_direct = false;
  o.simplify = "ompl_default";
  return o;
}

void RunPlanning(benchmark::State& state, bool baseline) {
  const Setup& s = GetSetup();
  CollisionOptions co;
  co.bounding_sphere_culling = !baseline;
  CollisionWorld world(s.model, co);
  CollisionOptions exact_options;
  exact_options.robot_padding_m = 0.0;
  CollisionWorld exact(s.model, exact_options);  // the real geometry, for the re-check
  MotionPlanner planner(&world);
  const PlannerOptions po = baseline ? BaselineOptions() : OursOptions();
  std::vector<double> times_ms, cpu_ms, lengths, checks;
  int success = 0, direct = 0, free_paths = 0;
  for (auto _ : state) {
    for (const Problem& p : s.problems) {
      world.SetEnvironment(MakeScene({}, p.objects, 0));
      exact.SetEnvironment(MakeScene({}, p.objects, 0));
      const PlanResult r = planner.Plan(HomePosition(), p.goal, po);
      times_ms.push_back(r.planning_time_s * 1e3);
      cpu_ms.push_back(r.planning_cpu_time_s * 1e3);
      checks.push_back(static_cast<double>(r.collision_checks));
      if (!r.success) continue;
      ++success;
      direct += r.direct;
      lengths.push_back(r.path_length_rad);
      free_paths += IsPathCollisionFree(exact, r.path, 0.002);
    }
  }
  const double n = static_cast<double>(s.problems.size());
  state.counters["problems"] = n;
  state.counters["success_pct"] = 100.0 * success / n;
  state.counters["direct_pct"] = 100.0 * direct / n;
  state.counters["free_at_2mrad_pct"] = 100.0 * free_paths / std::max(1, success);
  state.counters["median_ms"] = Percentile(times_ms, 0.5);
  state.counters["p95_ms"] = Percentile(times_ms, 0.95);
  state.counters["cpu_median_ms"] = Percentile(cpu_ms, 0.5);
  state.counters["cpu_p95_ms"] = Percentile(cpu_ms, 0.95);
  state.counters["median_path_rad"] = Percentile(lengths, 0.5);
  state.counters["median_checks"] = Percentile(checks, 0.5);
  state.counters["pre_grasp_failed"] = s.unreachable;
  state.counters["pg_no_ik"] = s.no_ik;
  state.counters["pg_in_collision"] = s.in_collision;
  state.counters["pg_unreachable"] = s.out_of_reach;
  state.counters["pg_opposite_side"] = s.opposite;
  state.counters["poses"] = s.poses;
}

void BM_PlanPreGrasp_Ours(benchmark::State& state) { RunPlanning(state, false); }
void BM_PlanPreGrasp_BaselineOmplFcl(benchmark::State& state) { RunPlanning(state, true); }
BENCHMARK(BM_PlanPreGrasp_Ours)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_PlanPreGrasp_BaselineOmplFcl)->Iterations(1)->Unit(benchmark::kSecond);

// Collision checks per second on random joint vectors in a three-object scene.
void RunChecks(benchmark::State& state, bool culling) {
  const Setup& s = GetSetup();
  CollisionOptions co;
  co.bounding_sphere_culling = culling;
  CollisionWorld world(s.model, co);
  world.SetEnvironment(MakeScene({}, s.problems.front().objects, 0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<JointVector> qs(1024);
  const JointVector lo = s.model.lower_limits(), hi = s.model.upper_limits();
  for (auto& q : qs)
    for (int i = 0; i < kNumJoints; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
  size_t k = 0, free = 0;
  for (auto _ : state) free += world.IsCollisionFree(qs[k++ & 1023]);
  state.SetItemsProcessed(state.iterations());
  state.counters["free_pct"] = 100.0 * free / state.iterations();
}
void BM_CollisionCheck_Ours(benchmark::State& state) { RunChecks(state, true); }
void BM_CollisionCheck_PlainFcl(benchmark::State& state) { RunChecks(state, false); }
BENCHMARK(BM_CollisionCheck_Ours);
BENCHMARK(BM_CollisionCheck_PlainFcl);

void BM_ForwardKinematics(benchmark::State& state) {
  const Setup& s = GetSetup();
  JointVector q = HomePosition();
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.model.CalcHandPose(q));
    q[0] += 1e-9;
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematicsPreGrasp(benchmark::State& state) {
  const Setup& s = GetSetup();
  const InverseKinematics ik(s.model, s.model.X_7_hand());
  size_t k = 0;
  int iterations = 0, solved = 0;
  for (auto _ : state) {
    const Problem& p = s.problems[k++ % s.problems.size()];
    const IkResult r = ik.Solve(s.model.CalcHandPose(p.goal), {HomePosition()});
    iterations += r.iterations;
    solved += r.success;
  }
  state.counters["mean_iterations"] = static_cast<double>(iterations) / state.iterations();
  state.counters["solved_pct"] = 100.0 * solved / state.iterations();
}
BENCHMARK(BM_InverseKinematicsPreGrasp)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ssg::arm

// --poses=N, --seed=S and --range=R (ours' RRTConnect range [rad]) are ours; everything
// else goes to Google Benchmark.
int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::sscanf(argv[i], "--poses=%d", &ssg::arm::g_poses) == 1) continue;
    if (std::sscanf(argv[i], "--seed=%u", &ssg::arm::g_seed) == 1) continue;
    if (std::sscanf(argv[i], "--range=%lf", &ssg::arm::g_range_rad) == 1) continue;
    rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  ssg::arm::MotionPlanner::SeedRandomness(ssg::arm::g_seed);
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
