#pragma once

// One description per parameter field, next to the field.
//
// A plain parameter struct of a library (a control law, a planner, the simulated world)
// says what each of its fields is in one template member, in the manner of Drake's
// `Serialize(Archive*)` with `DRAKE_NVP`, plus the unit, range and meaning that a
// deployment file, `ssg plugins --params` and the plugin README need:
//
//   struct Params {
//     double slide_force_n = 1.0;
//     bool hold = false;
//     Schedule schedule;
//     template <typename Archive>
//     void Describe(Archive* a) {
//       a->Visit("slide_force_n", &slide_force_n, {"N", 0.05, 10.0, "F_n against the table"});
//       a->Visit("hold", &hold, {"keep the height after contact"});
//       a->Visit("schedule", &schedule);  // nested: its names are prefixed "schedule_"
//     }
//   };
//
// The struct's own initial values are the defaults. This header has no dependency: the
// libraries stay free of the framework; the framework's ParamArchive (param_archive.h)
// turns a description into declared parameters and fills the struct at configure.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ssg {

/// What a parameter field is: unit, inclusive range (numbers, and each element of a
/// list), allowed strings, and a one-line description.
struct FieldInfo {
  /// A number with a unit and a range; `{}` for an open end.
  FieldInfo(const char* unit_, std::optional<double> min_, std::optional<double> max_,
            const char* description_)
      : unit(unit_), min(min_), max(max_), description(description_) {}
  /// A flag, a name or a path: no unit, no range.
  FieldInfo(const char* description_) : description(description_) {}  // NOLINT: implicit
  /// A string from a fixed set.
  static FieldInfo OneOf(std::vector<std::string> choices, const char* description) {
    FieldInfo f(description);
    f.choices = std::move(choices);
    return f;
  }

  const char* unit = "";
  std::optional<double> min;
  std::optional<double> max;
  const char* description = "";
  std::vector<std::string> choices;
  /// A quantity of the cell (the table, the camera, the robot model) that several
  /// plugins share under this name: a deployment sets it once, in its `cell`, and
  /// `ssg validate` refuses two components that disagree on it (docs/deployments.md).
  bool cell = false;
};

/// Marks `info` as a cell quantity (see FieldInfo::cell).
inline FieldInfo CellQuantity(FieldInfo info) {
  info.cell = true;
  return info;
}

}  // namespace ssg
