// ssg gii: Table 3.2 (thesis section 3.1) reproduced with the hand model closing on the
// sphere, the cylinder and the cuboid, beside the thesis's values.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "cli_util.h"
#include "ssg/hand/grasp_analysis.h"

namespace ssg::hand::cli {
namespace {

// The contact model of the command line.
ContactOptions OptionsOf(bool one_contact, bool no_scoop, bool no_palm, const std::string& contact,
                         double unit_m) {
  ContactOptions opt;
  opt.wrap_fingers = !one_contact;
  opt.scoop_contacts = !no_scoop;
  opt.palm_contacts = !no_palm;
  if (contact == "hard") {
    opt.contact_model = ContactModel::kHardFinger;
  } else if (contact == "soft") {
    opt.contact_model = ContactModel::kSoftFinger;
  } else if (contact == "complete") {
    opt.contact_model = ContactModel::kComplete;
  } else {
    throw UsageError("--contact must be hard, soft or complete, not '" + contact + "'");
  }
  if (!std::isfinite(unit_m) || unit_m <= 0.0 || unit_m > 1.0) {
    throw UsageError("--unit-m must be in (0, 1] m");
  }
  opt.length_unit_m = unit_m;
  return opt;
}

// Which settings rank first as the one free placement parameter varies: the thesis's
// winners are C1 (row 0), C2 (row 7) and C3 (row 8).
int RunSpacingSweep(const ContactOptions& opt) {
  std::printf("spacing[mm]  sphere          cylinder        cuboid          thesis's three\n");
  for (int mm = 56; mm <= 90; mm += 2) {
    HandGeometry g;
    g.finger_spacing_m = mm * 1e-3;
    const std::vector<GiiRow> rows = ReproduceTable32(HandModel{g}, opt);
    std::printf("%11d ", mm);
    int hits = 0;
    for (int ob = 0; ob < 3; ++ob) {
      int best = 4 * ob;
      for (int i = 4 * ob; i < 4 * ob + 4; ++i) {
        if (rows[i].gii > rows[best].gii) best = i;
      }
      hits += best == (ob == 0 ? 0 : ob == 1 ? 7 : 8);
      std::printf(" %-15s", rows[best].setting_text.c_str());
    }
    std::printf(" %s\n", hits == 3 ? "yes" : "no");
  }
  return 0;
}

using BestRows = std::map<std::string, const GiiRow*>;  // per object

void PrintJson(const std::vector<GiiRow>& rows, const BestRows& ours, const BestRows& thesis) {
  Json j = Json::array();
  for (const auto& r : rows) {
    j.push_back({{"object", r.object},
                 {"setting", r.setting_text},
                 {"theta_left_rad", r.setting.theta_left_rad},
                 {"theta_right_rad", r.setting.theta_right_rad},
                 {"gii", r.gii},
                 {"thesis_gii", r.thesis_gii},
                 {"both_fingers_touch", r.feasible},
                 {"contacts",
                  {{"left", r.left_contacts},
                   {"right", r.right_contacts},
                   {"support", r.support_contacts}}}});
  }
  Json best;
  for (const auto& [obj, r] : ours) {
    best[obj] = {{"ours", r->setting_text}, {"thesis", thesis.at(obj)->setting_text}};
  }
  std::cout << Json{{"rows", j}, {"best", best}}.dump(2) << "\n";
}

void PrintText(const std::vector<GiiRow>& rows, const BestRows& ours, const BestRows& thesis) {
  std::printf("%-9s %-16s %9s %9s  %s\n", "object", "thetaL, thetaR", "GII ours", "thesis",
              "contacts L/R/support");
  for (const auto& r : rows) {
    std::printf("%-9s %-16s %9.5f %9.4f  %d/%d/%d %s\n", r.object.c_str(), r.setting_text.c_str(),
                r.gii, r.thesis_gii, r.left_contacts, r.right_contacts, r.support_contacts,
                r.feasible ? "" : "(a finger misses or starts inside the object)");
  }
  for (const auto& [obj, r] : ours) {
    std::printf("best for %-9s ours %-14s thesis %s\n", obj.c_str(), r->setting_text.c_str(),
                thesis.at(obj)->setting_text.c_str());
  }
  std::printf("note: the thesis's cuboid (2π/3, -π/6) = 0.093 is read as 0.0093; ours %.4f\n",
              rows[10].gii);
}

// Table 3.2 beside the thesis's, with the best-ranked setting per object.
int RunTable32(const ContactOptions& opt, bool json) {
  const std::vector<GiiRow> rows = ReproduceTable32(HandModel{}, opt);
  BestRows ours, thesis;
  for (const auto& r : rows) {
    if (!ours[r.object] || r.gii > ours[r.object]->gii) ours[r.object] = &r;
    if (!thesis[r.object] || r.thesis_gii > thesis[r.object]->thesis_gii) thesis[r.object] = &r;
  }
  // The thesis's cuboid (2π/3, -π/6) = 0.093 reads as a typo for 0.0093: its own choice
  // (C3 for the cuboid) is only the best with 0.0093.
  thesis["cuboid"] = &rows[8];
  if (json) {
    PrintJson(rows, ours, thesis);
  } else {
    PrintText(rows, ours, thesis);
  }
  return 0;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "Grasp Isotropy Index of the 12 settings of Table 3.2 (GII = sigma_min(G)/sigma_max(G) "
      "about the object centre; by default hard-finger contacts on every phalanx of the "
      "wrapped fingers, on the scoop and on the palm, G in mm as in SynGrasp)"};
  bool json = false, one_contact = false, no_scoop = false, no_palm = false, sweep = false;
  std::string contact = "hard";
  double unit_m = 1e-3;
  app.add_flag("--json", json, "JSON on stdout");
  app.add_flag("--one-contact", one_contact,
               "one contact per finger where it first meets the object (the first version)");
  app.add_flag("--no-scoop", no_scoop, "no support contacts on the scoop");
  app.add_flag("--no-palm", no_palm, "no contacts on the palm");
  app.add_option("--contact", contact, "contact model: hard, soft, complete");
  app.add_option("--unit-m", unit_m, "length unit of G [m]: 0.001 (mm, SynGrasp) or 1 (m)");
  app.add_flag("--spacing-sweep", sweep,
               "the best setting per object for finger spacings 56-90 mm (the rest of the "
               "geometry as in HandGeometry)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const ContactOptions opt = OptionsOf(one_contact, no_scoop, no_palm, contact, unit_m);
  return sweep ? RunSpacingSweep(opt) : RunTable32(opt, json);
}

}  // namespace
}  // namespace ssg::hand::cli

int main(int argc, char** argv) {
  return ssg::hand::cli::RunMain("ssg gii", &ssg::hand::cli::Run, argc, argv);
}
