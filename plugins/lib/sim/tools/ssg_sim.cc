// ssg sim --objects FILE [--scene FILE] [--duration S] [--seed S] [--json] [--view PNG]
//         [--mjcf FILE]
// Runs the MuJoCo cell alone (the arm holding q_home, the hand open in C1) and reports
// how fast it ran and where the objects ended up; optionally a rendered picture of the
// final scene and the MJCF. Without --scene every catalog object is laid out on the
// table (ssg::sim::DefaultLayout).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ssg/perception/object_catalog.h"
#include "ssg/sim/default_layout.h"
#include "ssg/sim/world.h"

namespace {

namespace sp = ssg::perception;
namespace ss = ssg::sim;
using Json = nlohmann::ordered_json;

/// Bad command-line input: exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// q_home of Fig. 3.15 (docs/arm.md): the tool pointing down 0.4 m in front of the base.
const ssg::arm::JointVector kHome =
    (ssg::arm::JointVector() << 0.0, 0.0, 0.0, -1.69, 0.0, 1.46, 0.76).finished();

// Where --view looks from: in front of the table and to the right of the robot, above it.
const Eigen::Vector3d kViewEye(2.0, -1.35, 1.15);
const Eigen::Vector3d kViewTarget(0.45, 0.0, 0.2);
constexpr int kViewWidth = 960;
constexpr int kViewHeight = 720;

Json Xyz(const Eigen::Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

std::string Fmt(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "[%7.4f, %7.4f, %7.4f]", p.x(), p.y(), p.z());
  return buf;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "Runs the MuJoCo cell alone (iiwa 7 holding q_home, Soft ScoopGripper open in C1, "
      "table, objects) and prints the real-time factor and the objects' final positions "
      "[m, base frame]. docs/sim.md"};
  std::string objects, scene, view, mjcf;
  double duration_s = 2.0;
  int64_t seed = 1;
  bool json = false;
  app.add_option("--objects", objects, "object catalog (YAML, docs/formats.md)")->required();
  app.add_option("--scene", scene,
                 "scene file (YAML); default: every catalog object on the table, separated");
  app.add_option("--duration", duration_s, "simulated time [s], in (0, 3600]")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the world's noise (>= 0)")->capture_default_str();
  app.add_flag("--json", json, "JSON on stdout");
  app.add_option("--view", view, "write a rendered picture of the final scene to this PNG");
  app.add_option("--mjcf", mjcf, "write the MJCF the world was compiled from to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    throw UsageError(std::string(e.what()) + " (ssg sim --help lists the options)");
  }
  if (!std::isfinite(duration_s) || duration_s <= 0 || duration_s > 3600) {
    throw UsageError("--duration " + std::to_string(duration_s) +
                     ": expected simulated seconds in (0, 3600]");
  }
  if (seed < 0) throw UsageError("--seed " + std::to_string(seed) + ": expected >= 0");
  if (!view.empty() && (view.size() < 4 || view.substr(view.size() - 4) != ".png")) {
    throw UsageError("--view '" + view + "': expected a .png file name");
  }

  ss::WorldSpec spec;
  try {
    spec.catalog = sp::ObjectCatalog::Load(objects);
    spec.scene = scene.empty() ? ss::DefaultLayout(spec.catalog) : sp::Scene::Load(scene, spec.catalog);
  } catch (const sp::FormatError& e) {
    throw UsageError(e.what());
  } catch (const ss::SimError& e) {
    throw UsageError(e.what());
  }
  spec.q_initial_rad = kHome;
  spec.seed = static_cast<uint64_t>(seed);
  ss::World world(spec);
  if (!mjcf.empty()) {
    std::ofstream out(mjcf);
    out << world.mjcf();
    if (!out) throw UsageError("--mjcf '" + mjcf + "': cannot write the file");
  }
  world.CommandJoints(kHome, ssg::arm::JointVector::Zero());
  const std::vector<ss::ObjectState> initial = world.Objects();

  const double dt_s = world.spec().physics.timestep_s;
  const int steps = std::max(1, static_cast<int>(std::lround(duration_s / dt_s)));
  const auto t0 = std::chrono::steady_clock::now();
  world.Step(steps);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double simulated_s = steps * dt_s;
  const double rtf = simulated_s / wall_s;
  const std::vector<ss::ObjectState> final_states = world.Objects();

  double render_ms = 0;
  if (!view.empty()) {
    const auto r0 = std::chrono::steady_clock::now();
    const std::vector<uint8_t> rgb = world.RenderRgb(kViewWidth, kViewHeight, kViewEye, kViewTarget);
    render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    ss::WritePng(view, kViewWidth, kViewHeight, rgb);
  }

  if (json) {
    Json j;
    j["real_time_factor"] = rtf;
    j["simulated_s"] = simulated_s;
    j["wall_s"] = wall_s;
    j["steps"] = steps;
    j["timestep_s"] = dt_s;
    j["seed"] = seed;
    j["objects"] = Json::array();
    for (size_t i = 0; i < final_states.size(); ++i) {
      j["objects"].push_back(Json{{"name", final_states[i].name},
                                  {"initial", Xyz(initial[i].X_base_object.translation())},
                                  {"final", Xyz(final_states[i].X_base_object.translation())}});
    }
    if (!view.empty()) j["view"] = Json{{"file", view}, {"width", kViewWidth}, {"height", kViewHeight}, {"render_ms", render_ms}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%zu object(s), %.3f s simulated (%d steps of %g ms) in %.3f s: real-time factor %.1f\n",
              final_states.size(), simulated_s, steps, dt_s * 1e3, wall_s, rtf);
  std::printf("%-22s %-27s %-27s %s\n", "object", "initial [m]", "final [m]", "moved [mm]");
  for (size_t i = 0; i < final_states.size(); ++i) {
    const Eigen::Vector3d a = initial[i].X_base_object.translation();
    const Eigen::Vector3d b = final_states[i].X_base_object.translation();
    std::printf("%-22s %s %s %8.2f\n", final_states[i].name.c_str(), Fmt(a).c_str(), Fmt(b).c_str(),
                (b - a).norm() * 1e3);
  }
  if (!view.empty()) {
    std::printf("wrote %s (%d x %d px, rendered in %.0f ms)\n", view.c_str(), kViewWidth,
                kViewHeight, render_ms);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "ssg sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ssg sim: " << e.what() << "\n";
    return 1;
  }
}
