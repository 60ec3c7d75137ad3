#include "thesis_selector.h"

#include "ssg/framework/registry.h"

namespace ssg::selector {

ThesisSelectorPlugin::ThesisSelectorPlugin() {
  DeclareString("thresholds", "parameters", {"parameters", "derived"},
                "'parameters': h_thold_m and l_thold_m below; 'derived': from the hand model's "
                "C2/C3 closure signatures (section 3.2)");
  DeclareDouble("h_thold_m", 0.097, 0.01, 0.5, "m",
                "objects lower than this are grasped with C1 (thesis: 9.7 cm)");
  DeclareDouble("l_thold_m", 0.116, 0.01, 0.5, "m",
                "tall objects longer than this are grasped with C3, else C2 (thesis: 11.6 cm)");
}

std::unique_ptr<hand::ConfigSelector> ThesisSelectorPlugin::MakeSelector() const {
  const hand::HandModel model;
  hand::Thresholds t{parameters().GetDouble("h_thold_m"), parameters().GetDouble("l_thold_m")};
  if (parameters().GetString("thresholds") == "derived") t = hand::DeriveThresholds(model);
  Info("thresholds: h_thold {:.4f} m, l_thold {:.4f} m ({})", t.h_thold_m, t.l_thold_m,
       parameters().GetString("thresholds"));
  return std::make_unique<hand::ThesisSelector>(model, t);
}

}  // namespace ssg::selector

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::selector::ThesisSelectorPlugin>("ssg.selector.thesis");
}
