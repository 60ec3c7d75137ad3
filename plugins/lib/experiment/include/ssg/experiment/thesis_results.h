#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ssg::experiment {

/// The thesis's hardware results, typed from its text (../shared/seeds thesis, chapter 4
/// and section 5.1), keyed by the object-pose names of data/objects/thesis.yaml.
/// Figs. 4.3-4.6 are images without numbers in the text: where a figure's value is not
/// also in Table 5.1 or the prose, it is absent (nullopt), never guessed.
struct ThesisObject {
  std::string catalog_name;  ///< data/objects/thesis.yaml
  int id = 0;                ///< Table 4.1's ID
  std::string thesis_name;   ///< as Table 4.1 spells it
  double weight_g = 0;       ///< Table 4.1
  double w_cm = 0, l_cm = 0, h_cm = 0;  ///< Table 4.1's box (this pose's, w <= l)
  std::string config;        ///< the configuration the thesis used for this pose
  /// Table 5.1, in percent; the scoop rates over the successes (eq. 4.2.1). Only the ten
  /// C2/C3 object-poses are in it.
  std::optional<double> succ_c2, succ_c3, scoop_c2, scoop_c3;
};

/// Table 4.1 (section 4.1) with Table 5.1's rates (section 5.1), 15 object-poses.
const std::vector<ThesisObject>& ThesisObjects();
/// nullptr when `catalog_name` is not one of them.
const ThesisObject* FindThesisObject(const std::string& catalog_name);

/// Section 5.1: 130 of 150 grasps succeeded (about 87 %), 109 of the 130 with the scoop
/// (about 84 %); the empirical l-threshold about 12.6 cm (Red Box) against 11.6 cm
/// estimated in section 3.2.
struct ThesisHeadline {
  int trials = 150, successes = 130, scoops = 109;
  double l_threshold_empirical_m = 0.126;
  double l_threshold_estimated_m = 0.116;
  /// Section 4.3: the fingers' contact threshold (about 1.4 N·m) and C1's largest
  /// finger torque (around 1.5 N·m), the only torque values in the text.
  double contact_threshold_nm = 1.4;
  double c1_max_finger_torque_nm = 1.5;
};
ThesisHeadline ThesisHeadlineFigures();

}  // namespace ssg::experiment
