// ssg gii: Table 3.2 (thesis section 3.1) reproduced with the hand model closing on the
// sphere, the cylinder and the cuboid, beside the thesis's values.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <map>

#include "cli_util.h"
#include "ssg/hand/grasp_analysis.h"

namespace ssg::hand::cli {
namespace {

int Run(int argc, char** argv) {
  CLI::App app{
      "Grasp Isotropy Index of the 12 settings of Table 3.2 (hard-finger contacts, "
      "GII = sigma_min(G)/sigma_max(G), G in m about the object centre)"};
  bool json = false;
  app.add_flag("--json", json, "JSON on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const std::vector<GiiRow> rows = ReproduceTable32(HandModel{});
  // Best-ranked setting per object, ours and the thesis's.
  std::map<std::string, const GiiRow*> ours, thesis;
  for (const auto& r : rows) {
    if (!ours[r.object] || r.gii > ours[r.object]->gii) ours[r.object] = &r;
    if (!thesis[r.object] || r.thesis_gii > thesis[r.object]->thesis_gii) thesis[r.object] = &r;
  }
  // The thesis's cuboid (2π/3, -π/6) = 0.093 reads as a typo for 0.0093: its own choice
  // (C3 for the cuboid) is only the best with 0.0093.
  thesis["cuboid"] = &rows[8];
  if (json) {
    Json j = Json::array();
    for (const auto& r : rows) {
      j.push_back({{"object", r.object},
                   {"setting", r.setting_text},
                   {"theta_left_rad", r.setting.theta_left_rad},
                   {"theta_right_rad", r.setting.theta_right_rad},
                   {"gii", r.gii},
                   {"thesis_gii", r.thesis_gii},
                   {"both_fingers_touch", r.feasible}});
    }
    Json best;
    for (const auto& [obj, r] : ours) {
      best[obj] = {{"ours", r->setting_text}, {"thesis", thesis[obj]->setting_text}};
    }
    std::cout << Json{{"rows", j}, {"best", best}}.dump(2) << "\n";
    return 0;
  }
  std::printf("%-9s %-16s %9s %9s  %s\n", "object", "thetaL, thetaR", "GII ours", "thesis", "");
  for (const auto& r : rows) {
    std::printf("%-9s %-16s %9.4f %9.4f  %s\n", r.object.c_str(), r.setting_text.c_str(), r.gii,
                r.thesis_gii, r.feasible ? "" : "(a finger misses or starts inside the object)");
  }
  for (const auto& [obj, r] : ours) {
    std::printf("best for %-9s ours %-14s thesis %s\n", obj.c_str(), r->setting_text.c_str(),
                thesis[obj]->setting_text.c_str());
  }
  std::printf("note: the thesis's cuboid (2π/3, -π/6) = 0.093 is read as 0.0093; ours %.4f\n",
              rows[10].gii);
  return 0;
}

}  // namespace
}  // namespace ssg::hand::cli

int main(int argc, char** argv) {
  try {
    return ssg::hand::cli::Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "ssg gii: " << e.what() << "\n";
    return 1;
  }
}
