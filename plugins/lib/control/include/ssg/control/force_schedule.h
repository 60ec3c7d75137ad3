#pragma once

namespace ssg::control {

/// The force set point of the descent as a function of the height above the table,
/// thesis section 3.3.3, Fig. 3.16: f = 2^h, saturated for h > 2.3.
///
/// Unit of h: the thesis gives neither the unit nor the figure's axis label in its
/// text, only the two requirements "1 N at z = 0" and "at most about 5 N". We read h in
/// centimetres: 2^2.3 = 4.92 N fits "about 5 N", and the saturation then starts 2.3 cm
/// above the table, below the pre-grasp offset of 5 cm (eq. 3.3.3), so the whole
/// descent from the pre-grasp pose starts at the maximum force and slows down only in
/// the last 2.3 cm. Read in metres the saturation would sit 2.3 m up (never reached);
/// in decimetres the force would be only 1.41 N at the pre-grasp height. The unit is
/// a parameter (`h_unit_m`), default 0.01 m.
class ForceSchedule {
 public:
  struct Params {
    double base = 2.0;  ///< f = base^h (not a parameter: 2 is the thesis's law)
    double h_unit_m = 0.01;
    double h_saturation = 2.3;

    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("h_unit_m", &h_unit_m,
               {"m", 1e-4, 10.0, "one unit of h in f = 2^h (Fig. 3.16): centimetres"});
      a->Visit("h_saturation", &h_saturation,
               {"", 0.0, 10.0, "h (in units) above which f is constant (2.3: 4.92 N)"});
    }
  };

  ForceSchedule() : ForceSchedule(Params{}) {}
  /// Throws std::invalid_argument if base <= 1, h_unit_m <= 0 or h_saturation < 0.
  explicit ForceSchedule(const Params& params);

  /// [N] set point at `height_m` [m] above the table. Heights below zero (the scoop
  /// pressed into a compliant surface) give the contact force 1 N, not less.
  double ForceAt(double height_m) const;
  /// [N] the saturated maximum, base^h_saturation (4.92 N with the defaults).
  double max_force_n() const;
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace ssg::control
