// ssg sim --objects FILE [--scene FILE] [--duration S] [--seed S] [--json] [--view PNG]
//         [--mjcf FILE]
// ssg sim --closure-signature [--fingers-only] [--samples N] [--json]
// Runs the MuJoCo cell alone (the arm holding q_home, the hand open in C1) and reports
// how fast it ran and where the objects ended up; optionally a rendered picture of the
// final scene and the MJCF. Without --scene every catalog object is laid out on the
// table (ssg::sim::DefaultLayout). With --closure-signature it closes the hand in free
// space for C1-C3 instead and prints the closure signature of the simulated closing
// beside the kinematic model's and Table 3.3 (thesis section 3.2).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ssg/hand/closure_signature.h"
#include "ssg/perception/object_catalog.h"
#include "ssg/sim/closure_tracking.h"
#include "ssg/sim/default_layout.h"
#include "ssg/sim/world.h"

namespace {

namespace sh = ssg::hand;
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

Json SignatureJson(const sh::ClosureSignature& cs) {
  return Json{{"v_cs", Xyz(cs.direction)},
              {"o_h", Xyz(cs.application_point_m)},
              {"stretches", Xyz(cs.stretches)},
              {"fit_rank", cs.fit.rank},
              {"underdetermined", cs.fit.underdetermined}};
}

double Deg(double rad) { return rad * 180.0 / M_PI; }

// [m] the largest distance a tracked point travels from open to closed.
double MaxTravel(const sh::ClosureTracks& tracks) {
  double d = 0;
  for (const auto& t : tracks.points_m) d = std::max(d, (t.back() - t.front()).norm());
  return d;
}

// One configuration's closure signature simulated and by the kinematic model.
struct ClosureRow {
  sh::NamedConfiguration config;
  ss::SimulatedClosureSignature sim;
  sh::ClosureSignature kin;
};

Json ClosureRowJson(const ClosureRow& r, const sh::ThesisClosureSignature& thesis) {
  const Eigen::Vector3d& v_sim = r.sim.signature.direction;
  const Eigen::Vector3d& o_sim = r.sim.signature.application_point_m;
  Json names = Json::array();
  for (const auto& n : r.sim.closure.tracks.names) names.push_back(n);
  Json s = SignatureJson(r.sim.signature);
  s["settle_time_s"] = r.sim.closure.settle_time_s;
  s["gripper_state"] = ssg::gripper::ToString(r.sim.closure.final_state);
  s["contact_detected"] = r.sim.closure.contact_detected;
  s["finger_position_rad"] = r.sim.closure.finger.position_rad;
  s["finger_load_nm"] = r.sim.closure.finger.load_nm;
  s["scoop_position_rad"] = r.sim.closure.scoop.position_rad;
  s["max_travel_m"] = MaxTravel(r.sim.closure.tracks);
  Json k = SignatureJson(r.kin);
  k["direction_error_deg"] = Deg(sh::AxisAngle(r.kin.direction, thesis.v_cs));
  k["o_h_error_m"] = (r.kin.application_point_m - thesis.o_h_m).norm();
  return Json{{"config", r.config.name},
              {"theta_left_rad", r.config.setting.theta_left_rad},
              {"theta_right_rad", r.config.setting.theta_right_rad},
              {"reference_points", names},
              {"simulated", s},
              {"kinematic", k},
              {"thesis", Json{{"v_cs", Xyz(thesis.v_cs)}, {"o_h", Xyz(thesis.o_h_m)}}},
              {"simulated_vs_kinematic_deg", Deg(sh::AxisAngle(v_sim, r.kin.direction))},
              {"simulated_vs_kinematic_o_h_m", (o_sim - r.kin.application_point_m).norm()},
              {"simulated_vs_thesis_deg", Deg(sh::AxisAngle(v_sim, thesis.v_cs))},
              {"simulated_vs_thesis_o_h_m", (o_sim - thesis.o_h_m).norm()}};
}

void PrintClosureRow(const ClosureRow& r, const sh::ThesisClosureSignature& thesis) {
  const Eigen::Vector3d& v_sim = r.sim.signature.direction;
  const Eigen::Vector3d& o_sim = r.sim.signature.application_point_m;
  const double kin_deg = Deg(sh::AxisAngle(v_sim, r.kin.direction));
  const double kin_m = (o_sim - r.kin.application_point_m).norm();
  std::printf("%-4s %-10s %s %s %9s %9s %9.1f %9.1f\n", r.config.name.c_str(), "simulated",
              Fmt(v_sim).c_str(), Fmt(o_sim).c_str(), "", "",
              Deg(sh::AxisAngle(v_sim, thesis.v_cs)), (o_sim - thesis.o_h_m).norm() * 1e3);
  std::printf("%-4s %-10s %s %s %9.1f %9.1f %9.1f %9.1f\n", "", "kinematic",
              Fmt(r.kin.direction).c_str(), Fmt(r.kin.application_point_m).c_str(), kin_deg,
              kin_m * 1e3, Deg(sh::AxisAngle(r.kin.direction, thesis.v_cs)),
              (r.kin.application_point_m - thesis.o_h_m).norm() * 1e3);
  std::printf("%-4s %-10s %s %s\n", "", "Table 3.3", Fmt(thesis.v_cs).c_str(),
              Fmt(thesis.o_h_m).c_str());
  const ss::SimulatedClosure& closure = r.sim.closure;
  std::printf(
      "     closing: %.3f s to settled, gripper %s%s, finger servo %.2f rad at %.2f N*m, "
      "scoop servo %.2f rad; stretches %s%s\n",
      closure.settle_time_s, ssg::gripper::ToString(closure.final_state),
      closure.contact_detected ? " (stall taken for a contact)" : "", closure.finger.position_rad,
      closure.finger.load_nm, closure.scoop.position_rad, Fmt(r.sim.signature.stretches).c_str(),
      r.sim.signature.fit.underdetermined ? ", fit underdetermined (< 4 non-coplanar points)" : "");
}

Json ThresholdsJson(const sh::Thresholds& t) {
  return {{"h_thold_m", t.h_thold_m}, {"l_thold_m", t.l_thold_m}};
}

// Section 3.2 steps 1-5 in the simulated hand for C1-C3 (ssg::sim::SimulateClosureSignature),
// beside the kinematic model (ssg cs) and the thesis's Table 3.3 (hand::ThesisTable33).
int RunClosureSignature(bool fingers_only, int samples, double finger_closed_rad, bool json) {
  ss::ClosureTrackingOptions options;
  options.gripper.finger_closed_rad = finger_closed_rad;
  options.drive = fingers_only ? ss::ClosingDrive::kFingersOnly : ss::ClosingDrive::kStateMachine;
  options.samples = samples;
  const ss::WorldSpec spec = ss::FreeSpaceWorldSpec();
  const sh::HandModel model(spec.hand);
  const char* drive = fingers_only ? "fingers_only" : "state_machine";
  const auto t0 = std::chrono::steady_clock::now();

  Json rows = Json::array();
  std::vector<sh::ClosureSignature> simulated, kinematic;
  if (!json) {
    std::printf(
        "closure signature by simulation (MuJoCo, hand in free space, drive %s to %.2f rad, %d "
        "samples; vectors in {H}, o_h in m)\n",
        drive, finger_closed_rad, samples);
    std::printf("%-4s %-10s %-27s %-27s %9s %9s %9s %9s\n", "cfg", "source", "v_CS", "o_h [m]",
                "d_sim[deg]", "d_sim[mm]", "d_th[deg]", "d_th[mm]");
  }
  for (const auto& thesis : sh::ThesisTable33()) {
    const sh::NamedConfiguration c = *sh::FindConfiguration(thesis.name);
    const ClosureRow row{
        c, ss::SimulateClosureSignature(spec, c, options),
        sh::ComputeClosureSignature(model.TrackClosure(c.setting, c.reference_points, samples))};
    simulated.push_back(row.sim.signature);
    kinematic.push_back(row.kin);
    if (json) {
      rows.push_back(ClosureRowJson(row, thesis));
    } else {
      PrintClosureRow(row, thesis);
    }
  }
  const sh::Thresholds th_sim = sh::DeriveThresholds(simulated[1], simulated[2]);
  const sh::Thresholds th_kin = sh::DeriveThresholds(kinematic[1], kinematic[2]);
  const sh::Thresholds th_thesis;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (json) {
    std::cout << Json{{"drive", drive},
                      {"finger_closed_rad", finger_closed_rad},
                      {"samples", samples},
                      {"rows", rows},
                      {"thresholds",
                       {{"simulated", ThresholdsJson(th_sim)},
                        {"kinematic", ThresholdsJson(th_kin)},
                        {"thesis", ThresholdsJson(th_thesis)}}},
                      {"wall_s", wall_s}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf(
      "thresholds: h_thold %.4f m simulated, %.4f kinematic, %.3f thesis; l_thold %.4f m "
      "simulated, %.4f kinematic, %.3f thesis\n",
      th_sim.h_thold_m, th_kin.h_thold_m, th_thesis.h_thold_m, th_sim.l_thold_m, th_kin.l_thold_m,
      th_thesis.l_thold_m);
  std::printf("(d_sim: simulated vs kinematic; d_th: vs Table 3.3; %.2f s wall)\n", wall_s);
  return 0;
}

// The command line.
struct SimArgs {
  std::string objects, scene, view, mjcf;
  double duration_s = 2.0;
  int64_t seed = 1;
  bool json = false;
  bool closure_signature = false, fingers_only = false;
  int samples = 41;
  double finger_closed_rad = ssg::gripper::GripperStateMachine::Params{}.finger_closed_rad;
  bool samples_given = false, finger_closed_given = false;
};

void CheckClosureSignatureArgs(const SimArgs& a) {
  if (!a.objects.empty() || !a.scene.empty() || !a.view.empty() || !a.mjcf.empty()) {
    throw UsageError(
        "--closure-signature closes the hand in free space: it takes no --objects, --scene, "
        "--view or --mjcf");
  }
  if (a.samples < 2 || a.samples > 10000) {
    throw UsageError("--samples " + std::to_string(a.samples) + ": expected a count in [2, 10000]");
  }
  if (!std::isfinite(a.finger_closed_rad) || a.finger_closed_rad <= 0 || a.finger_closed_rad > 6) {
    throw UsageError("--finger-closed-rad " + std::to_string(a.finger_closed_rad) +
                     ": expected a shaft angle in (0, 6] rad (the servo's winding range)");
  }
}

void CheckWorldArgs(const SimArgs& a) {
  if (a.fingers_only || a.samples_given || a.finger_closed_given)
    throw UsageError("--fingers-only, --samples and --finger-closed-rad need --closure-signature");
  if (a.objects.empty()) throw UsageError("--objects is required (or --closure-signature)");
  if (!std::isfinite(a.duration_s) || a.duration_s <= 0 || a.duration_s > 3600) {
    throw UsageError("--duration " + std::to_string(a.duration_s) +
                     ": expected simulated seconds in (0, 3600]");
  }
  if (a.seed < 0) throw UsageError("--seed " + std::to_string(a.seed) + ": expected >= 0");
  if (!a.view.empty() && (a.view.size() < 4 || a.view.substr(a.view.size() - 4) != ".png")) {
    throw UsageError("--view '" + a.view + "': expected a .png file name");
  }
}

// The cell with the catalog's objects, the arm at q_home.
ss::WorldSpec WorldSpecOf(const SimArgs& a) {
  ss::WorldSpec spec;
  try {
    spec.catalog = sp::ObjectCatalog::Load(a.objects);
    spec.scene =
        a.scene.empty() ? ss::DefaultLayout(spec.catalog) : sp::Scene::Load(a.scene, spec.catalog);
  } catch (const sp::FormatError& e) {
    throw UsageError(e.what());
  } catch (const ss::SimError& e) {
    throw UsageError(e.what());
  }
  spec.q_initial_rad = kHome;
  spec.seed = static_cast<uint64_t>(a.seed);
  return spec;
}

// What a run of the world measured.
struct WorldRun {
  int steps = 0;
  double dt_s = 0, wall_s = 0, simulated_s = 0, rtf = 0, render_ms = 0;
  std::vector<ss::ObjectState> initial, final_states;
};

void PrintWorldJson(const SimArgs& a, const WorldRun& r) {
  Json j;
  j["real_time_factor"] = r.rtf;
  j["simulated_s"] = r.simulated_s;
  j["wall_s"] = r.wall_s;
  j["steps"] = r.steps;
  j["timestep_s"] = r.dt_s;
  j["seed"] = a.seed;
  j["objects"] = Json::array();
  for (size_t i = 0; i < r.final_states.size(); ++i) {
    j["objects"].push_back(Json{{"name", r.final_states[i].name},
                                {"initial", Xyz(r.initial[i].X_base_object.translation())},
                                {"final", Xyz(r.final_states[i].X_base_object.translation())}});
  }
  if (!a.view.empty())
    j["view"] = Json{{"file", a.view},
                     {"width", kViewWidth},
                     {"height", kViewHeight},
                     {"render_ms", r.render_ms}};
  std::cout << j.dump(2) << "\n";
}

void PrintWorldText(const SimArgs& a, const WorldRun& r) {
  std::printf(
      "%zu object(s), %.3f s simulated (%d steps of %g ms) in %.3f s: real-time factor %.1f\n",
      r.final_states.size(), r.simulated_s, r.steps, r.dt_s * 1e3, r.wall_s, r.rtf);
  std::printf("%-22s %-27s %-27s %s\n", "object", "initial [m]", "final [m]", "moved [mm]");
  for (size_t i = 0; i < r.final_states.size(); ++i) {
    const Eigen::Vector3d p0 = r.initial[i].X_base_object.translation();
    const Eigen::Vector3d p1 = r.final_states[i].X_base_object.translation();
    std::printf("%-22s %s %s %8.2f\n", r.final_states[i].name.c_str(), Fmt(p0).c_str(),
                Fmt(p1).c_str(), (p1 - p0).norm() * 1e3);
  }
  if (!a.view.empty()) {
    std::printf("wrote %s (%d x %d px, rendered in %.0f ms)\n", a.view.c_str(), kViewWidth,
                kViewHeight, r.render_ms);
  }
}

// The cell alone for --duration with the arm holding q_home; the MJCF and the picture
// of the end on request.
int RunWorld(const SimArgs& a) {
  ss::World world(WorldSpecOf(a));
  if (!a.mjcf.empty()) {
    std::ofstream out(a.mjcf);
    out << world.mjcf();
    if (!out) throw UsageError("--mjcf '" + a.mjcf + "': cannot write the file");
  }
  world.CommandJoints(kHome, ssg::arm::JointVector::Zero());
  WorldRun r;
  r.initial = world.Objects();
  r.dt_s = world.spec().physics.timestep_s;
  r.steps = std::max(1, static_cast<int>(std::lround(a.duration_s / r.dt_s)));
  const auto t0 = std::chrono::steady_clock::now();
  world.Step(r.steps);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_s = r.steps * r.dt_s;
  r.rtf = r.simulated_s / r.wall_s;
  r.final_states = world.Objects();
  if (!a.view.empty()) {
    const auto r0 = std::chrono::steady_clock::now();
    const std::vector<uint8_t> rgb =
        world.RenderRgb(kViewWidth, kViewHeight, kViewEye, kViewTarget);
    r.render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    ss::WritePng(a.view, kViewWidth, kViewHeight, rgb);
  }
  if (a.json) {
    PrintWorldJson(a, r);
  } else {
    PrintWorldText(a, r);
  }
  return 0;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "Runs the MuJoCo cell alone (iiwa 7 holding q_home, Soft ScoopGripper open in C1, "
      "table, objects) and prints the real-time factor and the objects' final positions "
      "[m, base frame]. docs/sim.md"};
  SimArgs a;
  app.add_option("--objects", a.objects, "object catalog (YAML, docs/formats.md)");
  app.add_option("--scene", a.scene,
                 "scene file (YAML); default: every catalog object on the table, separated");
  app.add_option("--duration", a.duration_s, "simulated time [s], in (0, 3600]")
      ->capture_default_str();
  app.add_option("--seed", a.seed, "seed of the world's noise (>= 0)")->capture_default_str();
  app.add_flag("--json", a.json, "JSON on stdout");
  app.add_option("--view", a.view, "write a rendered picture of the final scene to this PNG");
  app.add_option("--mjcf", a.mjcf, "write the MJCF the world was compiled from to this file");
  app.add_flag("--closure-signature", a.closure_signature,
               "close the hand in free space for C1-C3 and print the closure signature beside "
               "the kinematic model's and Table 3.3 (no --objects needed)");
  app.add_flag("--fingers-only", a.fingers_only,
               "with --closure-signature: close with the finger servo alone (no scoop winding) "
               "instead of the gripper state machine");
  app.add_option("--samples", a.samples,
                 "with --closure-signature: samples per track, open to closed, in [2, 10000]")
      ->capture_default_str();
  app.add_option("--finger-closed-rad", a.finger_closed_rad,
                 "with --closure-signature: the finger servo's closing position [rad], in (0, 6] "
                 "(default: the gripper state machine's)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    throw UsageError(std::string(e.what()) + " (ssg sim --help lists the options)");
  }
  a.samples_given = app.count("--samples") > 0;
  a.finger_closed_given = app.count("--finger-closed-rad") > 0;
  if (a.closure_signature) {
    CheckClosureSignatureArgs(a);
    return RunClosureSignature(a.fingers_only, a.samples, a.finger_closed_rad, a.json);
  }
  CheckWorldArgs(a);
  return RunWorld(a);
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
