#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ssg/framework/error.h"

namespace ssg {

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList };

/// "bool", "int", "double", "string", "list of double".
const char* ParamTypeName(ParamType type);

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;

/// A parameter as a component declares it (OMPL's declareParam, with a unit).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::optional<double> min;          ///< inclusive; numbers and every list element
  std::optional<double> max;          ///< inclusive
  std::vector<std::string> choices;   ///< allowed strings; empty = any
  std::optional<size_t> list_size;    ///< required length of a list; empty = any
  std::string unit;                   ///< SI unit, e.g. "N", "m/s", "Hz"; "" if none
  std::string description;
  /// A quantity of the cell shared by the plugins that declare it under this name (the
  /// deployment's `cell` sets it; components must not disagree on it).
  bool cell = false;

  /// What values are allowed, for error messages: "a double in [0.1, 1000] Hz".
  std::string AllowedText() const;
  /// Empty if `value` is acceptable, otherwise why not (type, range, choice, size).
  std::string Check(const ParamValue& value) const;
};

/// Printable form of a value: 3, 0.25, true, "text", [1, 2, 3].
std::string FormatParamValue(const ParamValue& value);

/// The declared parameters of one component and their current values.
class ParameterSet {
 public:
  /// Declares a parameter. Throws ParameterError if the name is taken, is not a valid
  /// identifier ([a-z][a-z0-9_]*), or the default is not acceptable to the spec.
  void Declare(ParamSpec spec);

  /// Sets a value. Throws ParameterError naming the parameter and what is allowed.
  void Set(const std::string& name, ParamValue value);

  bool Has(const std::string& name) const { return specs_.count(name) != 0; }
  const ParamSpec& spec(const std::string& name) const;
  const std::map<std::string, ParamSpec>& specs() const { return specs_; }
  /// The names in the order they were declared (for listings and generated docs).
  const std::vector<std::string>& names() const { return order_; }
  const ParamValue& value(const std::string& name) const;

  bool GetBool(const std::string& name) const { return Get<bool>(name); }
  int64_t GetInt(const std::string& name) const { return Get<int64_t>(name); }
  double GetDouble(const std::string& name) const;  ///< also accepts an int parameter
  const std::string& GetString(const std::string& name) const { return Get<std::string>(name); }
  const std::vector<double>& GetDoubleList(const std::string& name) const {
    return Get<std::vector<double>>(name);
  }

 private:
  template <typename T>
  const T& Get(const std::string& name) const {
    const ParamValue& v = value(name);
    if (const T* p = std::get_if<T>(&v)) return *p;
    throw ParameterError("parameter '" + name + "' is a " + ParamTypeName(spec(name).type) +
                         ", read as another type (a bug in the component)");
  }

  std::map<std::string, ParamSpec> specs_;
  std::map<std::string, ParamValue> values_;
  std::vector<std::string> order_;
};

}  // namespace ssg
