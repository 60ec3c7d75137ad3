#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ssg/arm/collision_world.h"
#include "ssg/arm/robot_model.h"
#include "ssg/param_fields.h"

namespace ssg::arm {

/// Planners MotionPlanner accepts for PlannerOptions::planner.
const std::vector<std::string>& PlannerNames();

struct PlannerOptions {
  std::string planner = "RRTConnect";  ///< thesis choice (section 3.3.2); see PlannerNames()
  /// [rad] longest tree edge in joint space; 0 = OMPL's default (20% of the space's extent).
  double range_rad = 0.0;
  double timeout_s = 1.0;
  /// [rad] longest joint-space step between two collision checks along a motion.
  double resolution_rad = 0.01;
  /// Check the straight joint-space motion first and return it when it is free.
  bool try_direct = true;
  /// "none"; "shortcut": vertex reduction + shortcutting (fast); "ompl_default":
  /// SimpleSetup::simplifySolution() (OMPL's full simplifyMax, what a default setup runs).
  std::string simplify = "shortcut";

  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("planner", &planner,
             FieldInfo::OneOf(PlannerNames(), "OMPL planner (thesis: RRTConnect)"));
    a->Visit("range_rad", &range_rad,
             {"rad", 0.0, 10.0,
              "longest tree edge in joint space; 0 = OMPL's default (20% of the extent)"});
    a->Visit("timeout_s", &timeout_s, {"s", 1e-3, 60.0, "planning time limit per request"});
    a->Visit(
        "resolution_rad", &resolution_rad,
        {"rad", 1e-4, 0.2, "longest joint-space step between collision checks along a motion"});
    a->Visit("simplify", &simplify,
             FieldInfo::OneOf({"none", "shortcut", "ompl_default"},
                              "path simplification: vertex reduction + shortcuts, OMPL's full "
                              "simplifyMax, or none"));
    a->Visit("try_direct", &try_direct, {"return the straight joint-space motion when it is free"});
  }
};

struct PlanResult {
  bool success = false;
  std::string failure;  ///< why not, when !success: "start in collision: ...", "timeout ..."
  std::vector<JointVector> path;   ///< start and goal included
  double planning_time_s = 0;      ///< solve + simplification, wall clock
  double planning_cpu_time_s = 0;  ///< the same on this thread's CPU clock (load-independent)
  double path_length_rad = 0;      ///< sum of the joint-space (L2) lengths of the segments
  uint64_t collision_checks = 0;   ///< CollisionWorld checks done by this request
  bool direct = false;             ///< the straight motion was free
};

/// Joint-space motion planning with OMPL (Şucan et al. 2012) over a CollisionWorld:
/// RRTConnect (Kuffner & LaValle 2000) by default, as the thesis (section 3.3.2).
class MotionPlanner {
 public:
  explicit MotionPlanner(CollisionWorld* world);
  ~MotionPlanner();
  MotionPlanner(const MotionPlanner&) = delete;
  MotionPlanner& operator=(const MotionPlanner&) = delete;

  /// Throws ArmError for a joint vector out of limits or non-finite, or bad options
  /// (unknown planner or simplifier, non-positive timeout or resolution). A start or
  /// goal in collision, or no path within the timeout, is a failed result, not a throw.
  PlanResult Plan(const JointVector& start, const JointVector& goal, const PlannerOptions& options);

  /// Fixes OMPL's process-wide random seed; only the first call in a process counts
  /// (OMPL's rule), so call it before the first Plan.
  static void SeedRandomness(uint32_t seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Sum of the L2 lengths of the path's segments [rad].
double PathLength(const std::vector<JointVector>& path);

/// True when every state along the piecewise-linear path, sampled at most `step_rad`
/// apart, is collision-free.
bool IsPathCollisionFree(const CollisionWorld& world, const std::vector<JointVector>& path,
                         double step_rad);

}  // namespace ssg::arm
