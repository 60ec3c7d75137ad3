#include "thesis_selector.h"

#include "ssg/framework/registry.h"

namespace ssg::selector {
namespace {

/// Every valid box gets one named configuration, whatever its size: the configuration
/// swap of thesis section 5.1 (Table 5.1: the C2 objects grasped with C3 and the
/// reverse). v_CS, o_h and α are described for that configuration as the rule would.
class ForcedSelector final : public hand::ConfigSelector {
 public:
  ForcedSelector(const hand::HandModel& model, const std::string& name)
      : model_(model), config_(*hand::FindConfiguration(name)) {
    cs_ = hand::ComputeClosureSignature(model_, config_.setting, config_.reference_points);
  }
  hand::Selection Select(const hand::BoxSize& box) const override {
    hand::ValidateBox(box);
    return hand::Describe(model_, config_.name, config_.setting, cs_, box);
  }
  hand::SelectorSpec spec() const override { return {"ssg.selector.thesis", false, false}; }

 private:
  hand::HandModel model_;
  hand::NamedConfiguration config_;
  hand::ClosureSignature cs_;
};

}  // namespace

ThesisSelectorPlugin::ThesisSelectorPlugin() {
  DeclareString("thresholds", "parameters", {"parameters", "derived"},
                "'parameters': h_thold_m and l_thold_m below; 'derived': from the hand model's "
                "C2/C3 closure signatures (section 3.2)");
  DeclareDouble("h_thold_m", 0.097, 0.01, 0.5, "m",
                "objects lower than this are grasped with C1 (thesis: 9.7 cm)");
  DeclareDouble("l_thold_m", 0.116, 0.01, 0.5, "m",
                "tall objects longer than this are grasped with C3, else C2 (thesis: 11.6 cm)");
  DeclareString("force_config", "none", {"none", "C1", "C2", "C3"},
                "'none': the rule above; C1/C2/C3: every object gets that configuration (the "
                "configuration swap of section 5.1, Table 5.1)");
}

std::unique_ptr<hand::ConfigSelector> ThesisSelectorPlugin::MakeSelector() const {
  const hand::HandModel model;
  const std::string forced = parameters().GetString("force_config");
  if (forced != "none") {
    Info("force_config {}: every object gets {}, whatever its size", forced, forced);
    return std::make_unique<ForcedSelector>(model, forced);
  }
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
