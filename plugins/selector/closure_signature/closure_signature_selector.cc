#include "closure_signature_selector.h"

#include <cmath>

#include "ssg/framework/registry.h"

namespace ssg::selector {

ClosureSignatureSelectorPlugin::ClosureSignatureSelectorPlugin() {
  DeclareInt("grid_left_steps", 13, 1, 181, "",
             "values of theta_L in the grid (1 = the minimum only)");
  DeclareInt("grid_right_steps", 13, 1, 181, "", "values of theta_R in the grid");
  DeclareDouble("theta_left_min_rad", 0.0, -2 * M_PI, 2 * M_PI, "rad",
                "lowest theta_L of the grid");
  DeclareDouble("theta_left_max_rad", M_PI, -2 * M_PI, 2 * M_PI, "rad",
                "highest theta_L of the grid");
  DeclareDouble("theta_right_min_rad", -M_PI, -2 * M_PI, 2 * M_PI, "rad",
                "lowest theta_R of the grid");
  DeclareDouble("finger_yield_m", 0.025, 0.0, 0.1, "m",
                "how far an open soft finger may be pushed sideways by the object (0 = rigid)");
  DeclareDouble("theta_right_max_rad", 0.0, -2 * M_PI, 2 * M_PI, "rad",
                "highest theta_R of the grid");
}

std::unique_ptr<hand::ConfigSelector> ClosureSignatureSelectorPlugin::MakeSelector() const {
  hand::SettingGrid grid;
  grid.left_steps = static_cast<int>(parameters().GetInt("grid_left_steps"));
  grid.right_steps = static_cast<int>(parameters().GetInt("grid_right_steps"));
  grid.left_min_rad = parameters().GetDouble("theta_left_min_rad");
  grid.left_max_rad = parameters().GetDouble("theta_left_max_rad");
  grid.right_min_rad = parameters().GetDouble("theta_right_min_rad");
  grid.right_max_rad = parameters().GetDouble("theta_right_max_rad");
  auto sel = std::make_unique<hand::ClosureSignatureSelector>(
      hand::HandModel{}, grid, parameters().GetDouble("finger_yield_m"));
  Info("{} candidate settings (C1-C3 and a {} x {} grid)", sel->candidate_count(), grid.left_steps,
       grid.right_steps);
  return sel;
}

}  // namespace ssg::selector

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::selector::ClosureSignatureSelectorPlugin>("ssg.selector.closure_signature");
}
