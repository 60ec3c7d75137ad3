#pragma once

#include <memory>

#include "../common/selector_component.h"

namespace ssg::selector {

/// The thesis's future work (section 5.2): with motorised dovetail joints, the
/// closure signature of C1-C3 and of a grid of (θL, θR) settings is computed from the
/// hand model; for each detected box the settings the hand cannot perform on it are
/// discarded and the one minimising Q_DC (eq. 3.2.5) is chosen, the CS aligned as in
/// section 3.3.3.
///
/// Input `objects` (DetectedObjects); output `config` (GraspConfiguration): name C1,
/// C2, C3 or "custom", the angles, the approach axis and the tilt α. Parameters
/// (README.md): finger_yield_m, grid_left_steps, grid_right_steps, theta_left_min_rad,
/// theta_left_max_rad, theta_right_min_rad, theta_right_max_rad.
class ClosureSignatureSelectorPlugin final : public SelectorComponent {
 public:
  static constexpr const char* kDescription =
      "configuration selector searching finger settings online by closure signature and Q_DC";
  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    hand::SettingGrid grid;
    double finger_yield_m = 0.025;

    template <typename Archive>
    void Describe(Archive* a);
  };

  ClosureSignatureSelectorPlugin();

 private:
  std::unique_ptr<hand::ConfigSelector> MakeSelector() const override;

  Params p_;
};

}  // namespace ssg::selector
