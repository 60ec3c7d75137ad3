// ssg plan --object X,Y,YAW,W,L,H [--config C1|C2|C3] [--obstacle X,Y,YAW,W,L,H]... [--json]
// Plans home -> pre-grasp (thesis section 3.3.2) in the table scene.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_util.h"
#include "ssg/arm/grasp_planning.h"
#include "ssg/arm/time_parameterization.h"

#ifdef SSG_ARM_HAVE_HAND
#include "ssg/hand/config_selector.h"
#endif

namespace {

// The default selector: Fig. 3.9's rule, from the hand library when it is built.
std::string SelectConfig(double w, double l, double h) {
#ifdef SSG_ARM_HAVE_HAND
  const ssg::hand::ThesisSelector selector(ssg::hand::HandModel{}, ssg::hand::Thresholds{});
  return selector.Select(ssg::hand::BoxSize{w, l, h}).config;
#else
  (void)w;
  if (h < 0.097) return "C1";
  return l > 0.116 ? "C3" : "C2";
#endif
}

ssg::arm::ObjectBox ParseBox(const std::string& text, const std::string& option) {
  using namespace ssg::arm;
  const auto v = cli::ParseNumbers(text, 6, option, "X,Y,YAW,W,L,H in m, rad");
  for (int i = 3; i < 6; ++i)
    if (v[i] <= 0 || v[i] > 2.0) throw ArmError(option + ": the sides W, L, H must be in (0, 2] m");
  if (v[3] > v[4])
    throw ArmError(option + ": W (" + std::to_string(v[3]) + " m) must not exceed L (" +
                   std::to_string(v[4]) + " m): box x is along the shorter side on the table");
  return ObjectOnTable(v[0], v[1], v[2], v[3], v[4], v[5]);
}

// The command line.
struct PlanArgs {
  std::string object, config, start_joints, planner_name = "RRTConnect";
  std::vector<std::string> obstacles;
  bool json = false;
  double timeout_s = 1.0, resolution_rad = 0.01;
  unsigned seed = 1;
};

// What was planned, for the output.
struct PlanOutcome {
  std::string config;
  bool selected = false;  // the thesis rule chose the configuration
  ssg::arm::GraspPlan plan;
  std::vector<ssg::arm::TrajectoryPoint> trajectory;  // when the plan succeeded
};

// Plans the start (default q_home) to the pre-grasp of the object, among the obstacles.
PlanOutcome PlanObject(const PlanArgs& a) {
  using namespace ssg::arm;
  const RobotModel model = RobotModel::LoadDefault();
  std::vector<ObjectBox> objects{ParseBox(a.object, "--object")};
  for (const auto& o : a.obstacles) objects.push_back(ParseBox(o, "--obstacle"));
  JointVector start = HomePosition();
  if (!a.start_joints.empty())
    start = model.ToJointVector(
        cli::ParseNumbers(a.start_joints, kNumJoints, "--start", "q1,...,q7 in rad"), "--start");
  PlanOutcome out;
  const Eigen::Vector3d& s = objects[0].size_m;
  out.selected = a.config.empty();
  out.config = out.selected ? SelectConfig(s.x(), s.y(), s.z()) : a.config;

  MotionPlanner::SeedRandomness(a.seed);
  CollisionWorld world(model);
  MotionPlanner planner(&world);
  PlannerOptions po;
  po.planner = a.planner_name;
  po.timeout_s = a.timeout_s;
  po.resolution_rad = a.resolution_rad;
  out.plan = PlanToPreGrasp(out.config, objects, 0, start, {}, po, {}, &world, &planner);
  if (out.plan.success)
    out.trajectory = TimeParameterize(out.plan.plan.path, model.velocity_limits(),
                                      JointVector::Constant(2.0), 0.02);
  return out;
}

void PrintJson(const PlanOutcome& o) {
  using namespace ssg::arm;
  const GraspPlan& r = o.plan;
  nlohmann::json j{{"success", r.success},
                   {"failure", r.failure},
                   {"detail", r.detail},
                   {"config", o.config},
                   {"config_selected", o.selected},
                   {"planning_time_ms", r.plan.planning_time_s * 1e3},
                   {"waypoints", r.plan.path.size()},
                   {"path_length_rad", r.plan.path_length_rad},
                   {"collision_checks", r.plan.collision_checks}};
  if (r.pre_grasp.success) {
    j["side"] = ToString(r.pre_grasp.side);
    j["pre_grasp_hand"] = cli::PoseJson(r.pre_grasp.X_base_hand);
    j["pre_grasp_joints_rad"] = cli::VectorJson(r.pre_grasp.q);
    j["ik_iterations"] = r.pre_grasp.ik.iterations;
    j["ik_residual_m"] = r.pre_grasp.ik.position_error_m;
  }
  if (r.success) {
    j["trajectory_duration_s"] = o.trajectory.back().time_s;
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : r.plan.path) path.push_back(cli::VectorJson(q));
    j["path_rad"] = path;
  }
  std::cout << j.dump(2) << "\n";
}

void PrintText(const PlanOutcome& o) {
  using namespace ssg::arm;
  const GraspPlan& r = o.plan;
  std::cout << "configuration: " << o.config << (o.selected ? " (thesis rule, Fig. 3.9)" : "")
            << "\n";
  if (r.pre_grasp.success) {
    std::cout << "pre-grasp (" << ToString(r.pre_grasp.side) << " side): hand {H} "
              << cli::PoseText(r.pre_grasp.X_base_hand) << "\n"
              << "  joints " << cli::VectorText(r.pre_grasp.q) << " rad ("
              << r.pre_grasp.ik.iterations << " IK iterations)\n";
  }
  if (r.success) {
    std::cout << "path: " << r.plan.path.size() << " waypoints, " << r.plan.path_length_rad
              << " rad, planned in " << r.plan.planning_time_s * 1e3 << " ms with "
              << r.plan.collision_checks << " collision checks; trajectory "
              << o.trajectory.back().time_s << " s\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan the arm from q_home to the pre-grasp of an object on the table"};
  PlanArgs a;
  app.add_option("--object", a.object, "X,Y,YAW,W,L,H: the target on the table [m, rad]")
      ->required();
  app.add_option("--config", a.config, "finger configuration (default: thesis rule, Fig. 3.9)")
      ->check(CLI::IsMember({"C1", "C2", "C3"}));
  app.add_option("--obstacle", a.obstacles, "X,Y,YAW,W,L,H: another object (repeatable)");
  app.add_option("--start", a.start_joints, "q1,...,q7 [rad] start (default q_home)");
  app.add_option("--planner", a.planner_name, "RRTConnect, RRT, BiTRRT or KPIECE1");
  app.add_option("--timeout", a.timeout_s, "[s] planning timeout")->check(CLI::Range(1e-3, 600.0));
  app.add_option("--resolution", a.resolution_rad, "[rad] collision-check step along motions")
      ->check(CLI::Range(1e-4, 0.5));
  app.add_option("--seed", a.seed, "planner random seed");
  app.add_flag("--json", a.json, "JSON on stdout");
  CLI11_PARSE(app, argc, argv);
  try {
    const PlanOutcome o = PlanObject(a);
    if (a.json) {
      PrintJson(o);
    } else {
      PrintText(o);
    }
    if (!o.plan.success)
      std::cerr << "ssg plan: " << o.plan.failure << ": " << o.plan.detail << "\n";
    return o.plan.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ssg plan: " << e.what() << "\n";
    return 2;
  }
}
