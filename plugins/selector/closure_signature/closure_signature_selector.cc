#include "closure_signature_selector.h"

#include "ssg/framework/registry.h"

namespace ssg::selector {

template <typename Archive>
void ClosureSignatureSelectorPlugin::Params::Describe(Archive* a) {
  a->Visit("", &grid);
  a->Visit("finger_yield_m", &finger_yield_m,
           {"m", 0.0, 0.1,
            "how far an open soft finger may be pushed sideways by the object (0 = rigid)"});
}

ClosureSignatureSelectorPlugin::ClosureSignatureSelectorPlugin() { DeclareParams("", &p_); }

std::unique_ptr<hand::ConfigSelector> ClosureSignatureSelectorPlugin::MakeSelector() const {
  auto sel = std::make_unique<hand::ClosureSignatureSelector>(hand::HandModel{}, p_.grid,
                                                              p_.finger_yield_m);
  Info("{} candidate settings (C1-C3 and a {} x {} grid)", sel->candidate_count(),
       p_.grid.left_steps, p_.grid.right_steps);
  return sel;
}

}  // namespace ssg::selector

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::selector::ClosureSignatureSelectorPlugin>("ssg.selector.closure_signature");
}
