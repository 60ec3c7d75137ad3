// ssg select: the finger configuration for a bounding box (thesis Fig. 3.9, or the
// online closure-signature search of section 5.2).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_util.h"
#include "ssg/hand/config_selector.h"

namespace ssg::hand::cli {
namespace {

int Run(int argc, char** argv) {
  CLI::App app{
      "Choose the Soft ScoopGripper configuration for a box W,L,H [m] (w <= l on the "
      "table, h normal to it)"};
  std::string box_text, selector = "ssg.selector.thesis";
  bool json = false, derived = false;
  double h_thold = 0.097, l_thold = 0.116, yield_m = 0.025;
  app.add_option("--box", box_text, "W,L,H in m, e.g. 0.057,0.126,0.159")->required();
  app.add_option("--selector", selector,
                 "ssg.selector.thesis (Fig. 3.9) or ssg.selector.closure_signature (section 5.2)");
  app.add_option("--h-thold", h_thold, "thesis selector: h threshold [m]");
  app.add_option("--l-thold", l_thold, "thesis selector: l threshold [m]");
  app.add_option("--finger-yield", yield_m,
                 "closure_signature selector: sideways yield of an open soft finger [m], 0-0.1");
  app.add_flag("--derived-thresholds", derived,
               "thesis selector: thresholds from the hand model's C2/C3 CS instead");
  app.add_flag("--json", json, "JSON on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const auto v = ParseListAllowNonFinite(box_text);
  const BoxSize box{v[0], v[1], v[2]};
  ValidateBox(box);  // the message says which side and what is allowed
  const HandModel model;
  std::unique_ptr<ConfigSelector> sel;
  Thresholds th{h_thold, l_thold};
  if (selector == "ssg.selector.thesis" || selector == "thesis") {
    if (derived) th = DeriveThresholds(model);
    sel = std::make_unique<ThesisSelector>(model, th);
  } else if (selector == "ssg.selector.closure_signature" || selector == "closure_signature") {
    sel = std::make_unique<ClosureSignatureSelector>(model, SettingGrid{}, yield_m);
  } else {
    throw UsageError("--selector '" + selector +
                     "' is unknown; allowed: ssg.selector.thesis, ssg.selector.closure_signature");
  }
  const Selection s = sel->Select(box);
  const char* axis = s.approach == ApproachAxis::kObjectX ? "x" : "y";
  if (json) {
    std::cout << Json{{"selector", sel->spec().id},
                      {"config", s.config},
                      {"theta_left_rad", s.setting.theta_left_rad},
                      {"theta_right_rad", s.setting.theta_right_rad},
                      {"approach_axis", std::string("object_") + axis},
                      {"aligned_with", std::string(1, s.aligned_with)},
                      {"alpha_rad", s.alpha_rad},
                      {"q_dc_m", s.q_dc_m},
                      {"v_cs", Vec(s.closure_direction)},
                      {"o_h", Vec(s.closure_point_m)},
                      {"cm_in_hand_m", Vec(s.cm_in_hand_m)}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%s (theta_L %.4f rad, theta_R %.4f rad)\n", s.config.c_str(),
                s.setting.theta_left_rad, s.setting.theta_right_rad);
    std::printf("approach along the object's %s; CS aligned with %c; alpha %.4f rad (%.1f deg)\n",
                axis, s.aligned_with, s.alpha_rad, s.alpha_rad * 180 / M_PI);
    std::printf("Q_DC %.4f m; v_cs %s; o_h %s m in {H}\n", s.q_dc_m,
                Fmt(s.closure_direction).c_str(), Fmt(s.closure_point_m).c_str());
  }
  return 0;
}

}  // namespace
}  // namespace ssg::hand::cli

int main(int argc, char** argv) {
  return ssg::hand::cli::RunMain("ssg select", &ssg::hand::cli::Run, argc, argv);
}
