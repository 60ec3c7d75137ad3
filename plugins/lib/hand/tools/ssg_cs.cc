// ssg cs: closure signature of a finger setting (thesis section 3.2), Table 3.3 beside
// the thesis, and the identification of the unknown geometry from it.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_util.h"
#include "ssg/hand/closure_signature.h"

namespace ssg::hand::cli {
namespace {

DirectionRule ParseRule(const std::string& r) {
  if (r == "log") return DirectionRule::kLargestLogStretch;
  if (r == "largest") return DirectionRule::kLargestEigenvalue;
  if (r == "smallest") return DirectionRule::kSmallestEigenvalue;
  throw UsageError("--rule '" + r + "' is unknown; allowed: log, largest, smallest");
}

Json SignatureJson(const std::string& name, const FingerSetting& s, const ClosureSignature& cs) {
  Json j;
  j["config"] = name;
  j["theta_left_rad"] = s.theta_left_rad;
  j["theta_right_rad"] = s.theta_right_rad;
  j["v_cs"] = Vec(cs.direction);
  j["o_h"] = Vec(cs.application_point_m);
  j["stretches"] = Vec(cs.stretches);
  j["fit_rank"] = cs.fit.rank;
  j["underdetermined"] = cs.fit.underdetermined;
  return j;
}

Json GeometryJson(const HandGeometry& g) {
  return Json{
      {"mid_plane_x_m", g.mid_plane_x_m},         {"finger_spacing_m", g.finger_spacing_m},
      {"finger_base_y_m", g.finger_base_y_m},     {"finger_base_z_m", g.finger_base_z_m},
      {"flex_max_bend_rad", g.flex_max_bend_rad}, {"scoop_max_lift_rad", g.scoop_max_lift_rad}};
}

// Identifies the unknown geometry (finger base placement, bend, scoop lift) from
// Table 3.3 (Ceres), from a naive start and with the physical placement held.
int RunIdentify(const HandModel& model, bool json) {
  HandGeometry start;  // a naive symmetric start: centred fingers, no offsets
  start.mid_plane_x_m = 0.0;
  start.finger_spacing_m = 0.06;
  start.finger_base_y_m = 0.0;
  start.finger_base_z_m = 0.09;
  start.flex_max_bend_rad = M_PI / 4;
  start.scoop_max_lift_rad = 0.3;
  const IdentificationResult res = IdentifyGeometryFromTable33(start);
  // The same with the physical placement of HandGeometry held (spacing, base y, z):
  // what Table 3.3 asks of the rest (docs/hand.md).
  HandGeometry placed = model.geometry();
  placed.mid_plane_x_m = 0.0;
  placed.flex_max_bend_rad = M_PI / 4;
  placed.scoop_max_lift_rad = 0.3;
  const IdentificationResult held = IdentifyGeometryFromTable33(placed, false);
  if (json) {
    std::cout << Json{{"start", GeometryJson(start)},
                      {"identified", GeometryJson(res.geometry)},
                      {"max_angle_error_deg", res.max_angle_error_rad * 180 / M_PI},
                      {"max_o_h_error_m", res.max_point_error_m},
                      {"final_cost", res.final_cost},
                      {"placement_held",
                       {{"identified", GeometryJson(held.geometry)},
                        {"max_angle_error_deg", held.max_angle_error_rad * 180 / M_PI},
                        {"max_o_h_error_m", held.max_point_error_m},
                        {"final_cost", held.final_cost}}}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "identified from Table 3.3 (start: centred fingers):\n"
              << GeometryJson(res.geometry).dump(2) << "\n"
              << "max direction error " << res.max_angle_error_rad * 180 / M_PI
              << " deg, max o_h error " << res.max_point_error_m * 1000 << " mm, cost "
              << res.final_cost << "\n"
              << "with the placement of HandGeometry held (spacing, base y, base z):\n"
              << GeometryJson(held.geometry).dump(2) << "\n"
              << "max direction error " << held.max_angle_error_rad * 180 / M_PI
              << " deg, max o_h error " << held.max_point_error_m * 1000 << " mm, cost "
              << held.final_cost << "\n";
  }
  return 0;
}

// Table 3.3: C1-C3 beside the thesis, and the thresholds of section 3.2.
int RunTable(const HandModel& model, int samples, DirectionRule r, bool json) {
  Json rows = Json::array();
  std::vector<ClosureSignature> css;
  if (!json)
    std::printf("%-4s %-28s %-28s %-24s %-24s %8s %8s\n", "cfg", "v_CS (ours)", "v_CS (thesis)",
                "o_h [m] (ours)", "o_h [m] (thesis)", "dv[deg]", "do[mm]");
  for (const auto& t : ThesisTable33()) {
    const auto c = *FindConfiguration(t.name);
    const ClosureSignature cs =
        ComputeClosureSignature(model.TrackClosure(c.setting, c.reference_points, samples), r);
    css.push_back(cs);
    const double dv = AxisAngle(cs.direction, t.v_cs) * 180 / M_PI;
    const double dof = (cs.application_point_m - t.o_h_m).norm();
    Json j = SignatureJson(t.name, c.setting, cs);
    j["thesis_v_cs"] = Vec(t.v_cs);
    j["thesis_o_h"] = Vec(t.o_h_m);
    j["direction_error_deg"] = dv;
    j["o_h_error_m"] = dof;
    rows.push_back(j);
    if (!json) {
      std::printf("%-4s %-28s %-28s %-24s %-24s %8.2f %8.2f\n", t.name.c_str(),
                  Fmt(cs.direction).c_str(), Fmt(t.v_cs).c_str(),
                  Fmt(cs.application_point_m, 3).c_str(), Fmt(t.o_h_m, 3).c_str(), dv, dof * 1000);
    }
  }
  const Thresholds th = DeriveThresholds(css[1], css[2]);
  if (json) {
    std::cout << Json{{"rows", rows},
                      {"h_thold_m", th.h_thold_m},
                      {"l_thold_m", th.l_thold_m},
                      {"thesis_h_thold_m", 0.097},
                      {"thesis_l_thold_m", 0.116},
                      {"thesis_table_midpoint_l_thold_m", 0.1125},
                      {"thesis_experimental_l_thold_m", 0.126}}
                     .dump(2)
              << "\n";
  } else {
    std::printf(
        "h_thold %.4f m (thesis 0.097); l_thold %.4f m (thesis text 0.116, midpoint of "
        "its Table 3.3 0.1125, experiments ~0.126)\n",
        th.h_thold_m, th.l_thold_m);
  }
  return 0;
}

// The closure signature of configuration `config` or of the dovetail angles `angles`.
int RunSignature(const std::string& config, const std::string& angles, const HandModel& model,
                 int samples, DirectionRule r, bool json) {
  std::string name = "custom";
  FingerSetting setting;
  std::vector<ReferencePoint> points = DefaultReferencePoints();
  if (!config.empty()) {
    const auto c = FindConfiguration(config);
    if (!c) throw UsageError("--config '" + config + "' is unknown; allowed: C1, C2, C3");
    name = c->name;
    setting = c->setting;
    points = c->reference_points;
  } else {
    const auto v = ParseList(angles, 2, "--angles", "THETA_L,THETA_R in rad");
    setting = {v[0], v[1]};
    if (std::abs(v[0]) > 2 * M_PI || std::abs(v[1]) > 2 * M_PI) {
      throw UsageError("--angles: each angle must be within [-2π, 2π] rad");
    }
  }
  const ClosureSignature cs =
      ComputeClosureSignature(model.TrackClosure(setting, points, samples), r);
  if (json) {
    std::cout << SignatureJson(name, setting, cs).dump(2) << "\n";
  } else {
    std::printf("%s (theta_L %.4f rad, theta_R %.4f rad)\n", name.c_str(), setting.theta_left_rad,
                setting.theta_right_rad);
    std::printf("v_cs %s\no_h  %s m (in {H})\nstretches %s, fit rank %d%s\n",
                Fmt(cs.direction).c_str(), Fmt(cs.application_point_m).c_str(),
                Fmt(cs.stretches).c_str(), cs.fit.rank,
                cs.fit.underdetermined ? " (fewer than 4 non-coplanar points: unobserved "
                                         "directions taken as undeformed)"
                                       : "");
  }
  return 0;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "Closure signature of the Soft ScoopGripper (thesis section 3.2). Vectors in {H}: "
      "y out of the palm, z normal to the scoop, x = y x z; o_h in m."};
  std::string config, angles, rule = "log";
  bool json = false, table = false, identify = false;
  int samples = 41;
  app.add_option("--config", config, "C1, C2 or C3");
  app.add_option("--angles", angles, "THETA_L,THETA_R [rad], e.g. 1.5708,-1.5708");
  app.add_flag("--table", table, "Table 3.3: C1-C3 beside the thesis, and the thresholds");
  app.add_flag("--identify", identify,
               "identify the finger base placement (x, spacing, y, z), bend and scoop lift from "
               "Table 3.3 (Ceres)");
  app.add_option("--samples", samples, "samples of the closing motion (>= 2)");
  app.add_option("--rule", rule, "direction rule: log (|ln stretch| largest), largest, smallest");
  app.add_flag("--json", json, "JSON on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const int modes = !config.empty() + !angles.empty() + table + identify;
  if (modes != 1) {
    throw UsageError(
        "give exactly one of --config C1|C2|C3, --angles THETA_L,THETA_R, --table, --identify");
  }
  if (samples < 2 || samples > 100000) throw UsageError("--samples must be in [2, 100000]");
  const DirectionRule r = ParseRule(rule);
  const HandModel model;
  if (identify) return RunIdentify(model, json);
  if (table) return RunTable(model, samples, r, json);
  return RunSignature(config, angles, model, samples, r, json);
}

}  // namespace
}  // namespace ssg::hand::cli

int main(int argc, char** argv) {
  return ssg::hand::cli::RunMain("ssg cs", &ssg::hand::cli::Run, argc, argv);
}
