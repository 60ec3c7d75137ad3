// The one translation unit that includes OMPL (and through it Boost).
#include "ssg/arm/motion_planner.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ssg/arm/arm_error.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ssg::arm {
namespace {

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

JointVector ToJoints(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = v->values[i];
  return q;
}

void FromJoints(const JointVector& q, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < kNumJoints; ++i) v->values[i] = q[i];
}

}  // namespace

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> names{"RRTConnect", "RRT", "BiTRRT", "KPIECE1"};
  return names;
}

struct MotionPlanner::Impl {
  CollisionWorld* world;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
};

MotionPlanner::MotionPlanner(CollisionWorld* world) : impl_(std::make_unique<Impl>()) {
  // OMPL logs every solve at info level; the callers report what matters.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  impl_->world = world;
  const RobotModel& m = world->model();
  impl_->space = std::make_shared<ob::RealVectorStateSpace>(kNumJoints);
  ob::RealVectorBounds bounds(kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    bounds.setLow(i, m.joints()[i].lower_rad);
    bounds.setHigh(i, m.joints()[i].upper_rad);
  }
  impl_->space->setBounds(bounds);
  impl_->si = std::make_shared<ob::SpaceInformation>(impl_->space);
  CollisionWorld* w = world;
  impl_->si->setStateValidityChecker(
      [w](const ob::State* s) { return w->IsCollisionFree(ToJoints(s)); });
  impl_->si->setup();
}

MotionPlanner::~MotionPlanner() = default;

void MotionPlanner::SeedRandomness(uint32_t seed) {
  // OMPL takes its seed once per process, before the first sampler exists.
  static bool seeded = false;
  if (seeded) return;
  seeded = true;
  ompl::RNG::setSeed(seed);
}

namespace {

void CheckRequest(const RobotModel& m, const JointVector& start, const JointVector& goal,
                  const PlannerOptions& o) {
  m.ValidateJoints(start, "start");
  m.ValidateJoints(goal, "goal");
  const auto& names = PlannerNames();
  if (std::find(names.begin(), names.end(), o.planner) == names.end())
    throw ArmError("unknown planner '" + o.planner +
                   "': expected RRTConnect, RRT, BiTRRT or KPIECE1");
  if (o.simplify != "none" && o.simplify != "shortcut" && o.simplify != "ompl_default")
    throw ArmError("unknown simplification '" + o.simplify +
                   "': expected none, shortcut or ompl_default");
  if (!(o.timeout_s > 0) || !(o.resolution_rad > 0) || !(o.range_rad >= 0))
    throw ArmError("planner options: timeout_s and resolution_rad must be > 0, range_rad >= 0");
}

// An OMPL planner of type P with the range `range_rad` (0: OMPL's default).
template <typename P>
ob::PlannerPtr PlannerWithRange(const ob::SpaceInformationPtr& si, double range_rad) {
  auto p = std::make_shared<P>(si);
  if (range_rad > 0) p->setRange(range_rad);
  return p;
}

ob::PlannerPtr MakePlanner(const ob::SpaceInformationPtr& si, const PlannerOptions& o) {
  if (o.planner == "RRTConnect") return PlannerWithRange<og::RRTConnect>(si, o.range_rad);
  if (o.planner == "RRT") return PlannerWithRange<og::RRT>(si, o.range_rad);
  if (o.planner == "BiTRRT") return PlannerWithRange<og::BiTRRT>(si, o.range_rad);
  return PlannerWithRange<og::KPIECE1>(si, o.range_rad);
}

// Simplifies `path` as `simplify` says: none, shortcut or ompl_default.
void Simplify(const ob::SpaceInformationPtr& si, const std::string& simplify,
              og::PathGeometric* path) {
  og::PathSimplifier simplifier(si);
  if (simplify == "shortcut") {
    simplifier.reduceVertices(*path);
    simplifier.shortcutPath(*path);
  } else if (simplify == "ompl_default") {
    simplifier.simplifyMax(*path);
  }
}

}  // namespace

PlanResult MotionPlanner::Plan(const JointVector& start, const JointVector& goal,
                               const PlannerOptions& o) {
  CheckRequest(impl_->world->model(), start, goal, o);

  PlanResult r;
  const uint64_t checks0 = impl_->world->checks();
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  auto finish = [&](PlanResult& res) {
    res.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.planning_cpu_time_s = ThreadCpuSeconds() - cpu0;
    res.collision_checks = impl_->world->checks() - checks0;
    res.path_length_rad = PathLength(res.path);
    return res;
  };
  if (const std::string c = impl_->world->DescribeCollision(start); !c.empty()) {
    r.failure = "start in collision: " + c;
    return finish(r);
  }
  if (const std::string c = impl_->world->DescribeCollision(goal); !c.empty()) {
    r.failure = "goal in collision: " + c;
    return finish(r);
  }

  ob::SpaceInformationPtr& si = impl_->si;
  si->setStateValidityCheckingResolution(o.resolution_rad / impl_->space->getMaximumExtent());
  ob::ScopedState<> s(impl_->space), g(impl_->space);
  FromJoints(start, s.get());
  FromJoints(goal, g.get());

  if (o.try_direct && si->checkMotion(s.get(), g.get())) {
    r.success = true;
    r.direct = true;
    r.path = {start, goal};
    return finish(r);
  }

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  const ob::PlannerPtr planner = MakePlanner(si, o);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(o.timeout_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.failure = "no path found within the timeout of " + std::to_string(o.timeout_s) + " s (" +
                status.asString() + ")";
    return finish(r);
  }
  og::PathGeometric path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  Simplify(si, o.simplify, &path);
  for (size_t i = 0; i < path.getStateCount(); ++i) r.path.push_back(ToJoints(path.getState(i)));
  r.success = true;
  return finish(r);
}

double PathLength(const std::vector<JointVector>& path) {
  double len = 0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

bool IsPathCollisionFree(const CollisionWorld& world, const std::vector<JointVector>& path,
                         double step_rad) {
  if (path.empty()) return true;
  if (!world.IsCollisionFree(path.front())) return false;
  for (size_t i = 1; i < path.size(); ++i) {
    const JointVector d = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step_rad)));
    for (int k = 1; k <= n; ++k)
      if (!world.IsCollisionFree(path[i - 1] + d * (static_cast<double>(k) / n))) return false;
  }
  return true;
}

}  // namespace ssg::arm
