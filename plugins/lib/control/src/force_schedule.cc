#include "ssg/control/force_schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ssg::control {

ForceSchedule::ForceSchedule(const Params& params) : params_(params) {
  if (!(params.base > 1.0) || !(params.h_unit_m > 0.0) || !(params.h_saturation >= 0.0)) {
    throw std::invalid_argument(
        "ForceSchedule: need base > 1, h_unit_m > 0 and h_saturation >= 0; got base " +
        std::to_string(params.base) + ", h_unit_m " + std::to_string(params.h_unit_m) +
        ", h_saturation " + std::to_string(params.h_saturation));
  }
}

double ForceSchedule::ForceAt(double height_m) const {
  const double h = std::clamp(height_m / params_.h_unit_m, 0.0, params_.h_saturation);
  return std::pow(params_.base, h);
}

double ForceSchedule::max_force_n() const { return std::pow(params_.base, params_.h_saturation); }

}  // namespace ssg::control
