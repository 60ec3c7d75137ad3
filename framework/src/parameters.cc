#include "ssg/framework/parameters.h"

#include <cmath>
#include <regex>

#include <fmt/format.h>

namespace ssg {
namespace {

ParamType TypeOf(const ParamValue& v) {
  switch (v.index()) {
    case 0: return ParamType::kBool;
    case 1: return ParamType::kInt;
    case 2: return ParamType::kDouble;
    case 3: return ParamType::kString;
    default: return ParamType::kDoubleList;
  }
}

std::string FormatNumber(double x) { return fmt::format("{}", x); }

std::string RangeText(const ParamSpec& s) {
  if (s.min && s.max) return fmt::format("in [{}, {}]", FormatNumber(*s.min), FormatNumber(*s.max));
  if (s.min) return fmt::format(">= {}", FormatNumber(*s.min));
  if (s.max) return fmt::format("<= {}", FormatNumber(*s.max));
  return "";
}

std::string CheckNumber(const ParamSpec& s, double x, const std::string& what) {
  if (!std::isfinite(x)) return fmt::format("{} {} is not a finite number", what, FormatNumber(x));
  if ((s.min && x < *s.min) || (s.max && x > *s.max)) {
    return fmt::format("{} {} is out of range: allowed {}{}", what, FormatNumber(x), RangeText(s),
                       s.unit.empty() ? "" : " " + s.unit);
  }
  return "";
}

}  // namespace

const char* ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kDoubleList: return "list of double";
  }
  return "?";
}

std::string FormatParamValue(const ParamValue& v) {
  switch (v.index()) {
    case 0: return std::get<bool>(v) ? "true" : "false";
    case 1: return std::to_string(std::get<int64_t>(v));
    case 2: return FormatNumber(std::get<double>(v));
    case 3: return "\"" + std::get<std::string>(v) + "\"";
    default: {
      std::string out = "[";
      const auto& l = std::get<std::vector<double>>(v);
      for (size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + FormatNumber(l[i]);
      return out + "]";
    }
  }
}

std::string ParamSpec::AllowedText() const {
  std::string out = std::string(type == ParamType::kInt ? "an " : "a ") + ParamTypeName(type);
  if (type == ParamType::kString && !choices.empty()) {
    out += " in {";
    for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
    out += "}";
  }
  if (type == ParamType::kDoubleList && list_size) out += fmt::format(" of {} elements", *list_size);
  std::string range = RangeText(*this);
  if (!range.empty()) out += (type == ParamType::kDoubleList ? ", each " : " ") + range;
  if (!unit.empty()) out += " " + unit;
  return out;
}

std::string ParamSpec::Check(const ParamValue& value) const {
  ParamType got = TypeOf(value);
  if (got != type && !(type == ParamType::kDouble && got == ParamType::kInt)) {
    return fmt::format("expected {}, got {} {} ({})", AllowedText(),
                       got == ParamType::kInt ? "an" : "a", ParamTypeName(got),
                       FormatParamValue(value));
  }
  switch (type) {
    case ParamType::kInt:
      return CheckNumber(*this, static_cast<double>(std::get<int64_t>(value)), "value");
    case ParamType::kDouble: {
      double x = got == ParamType::kInt ? static_cast<double>(std::get<int64_t>(value))
                                        : std::get<double>(value);
      return CheckNumber(*this, x, "value");
    }
    case ParamType::kString: {
      if (choices.empty()) return "";
      const auto& s = std::get<std::string>(value);
      for (const auto& c : choices) {
        if (c == s) return "";
      }
      return fmt::format("\"{}\" is not allowed: expected {}", s, AllowedText());
    }
    case ParamType::kDoubleList: {
      const auto& l = std::get<std::vector<double>>(value);
      if (list_size && l.size() != *list_size) {
        return fmt::format("has {} elements, expected {}", l.size(), AllowedText());
      }
      for (size_t i = 0; i < l.size(); ++i) {
        std::string e = CheckNumber(*this, l[i], fmt::format("element {}", i));
        if (!e.empty()) return e;
      }
      return "";
    }
    case ParamType::kBool: return "";
  }
  return "";
}

void ParameterSet::Declare(ParamSpec spec) {
  static const std::regex kName("[a-z][a-z0-9_]*");
  if (!std::regex_match(spec.name, kName)) {
    throw ParameterError(fmt::format(
        "parameter name '{}' is not valid: use lower case letters, digits and '_', starting "
        "with a letter",
        spec.name));
  }
  if (specs_.count(spec.name) != 0) {
    throw ParameterError(fmt::format("parameter '{}' is declared twice", spec.name));
  }
  // Normalise an int default of a double parameter, so GetDouble always finds a double.
  if (spec.type == ParamType::kDouble && spec.default_value.index() == 1) {
    spec.default_value = static_cast<double>(std::get<int64_t>(spec.default_value));
  }
  std::string why = spec.Check(spec.default_value);
  if (!why.empty()) {
    throw ParameterError(
        fmt::format("default of parameter '{}' is not acceptable: {}", spec.name, why));
  }
  values_[spec.name] = spec.default_value;
  order_.push_back(spec.name);
  specs_.emplace(spec.name, std::move(spec));
}

const ParamSpec& ParameterSet::spec(const std::string& name) const {
  auto it = specs_.find(name);
  if (it == specs_.end()) {
    throw ParameterError(fmt::format("no parameter named '{}'", name));
  }
  return it->second;
}

void ParameterSet::Set(const std::string& name, ParamValue value) {
  const ParamSpec& s = spec(name);
  std::string why = s.Check(value);
  if (!why.empty()) throw ParameterError(fmt::format("parameter '{}': {}", name, why));
  if (s.type == ParamType::kDouble && value.index() == 1) {
    value = static_cast<double>(std::get<int64_t>(value));
  }
  values_[name] = std::move(value);
}

const ParamValue& ParameterSet::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ParameterError(fmt::format("no parameter named '{}'", name));
  return it->second;
}

double ParameterSet::GetDouble(const std::string& name) const {
  const ParamValue& v = value(name);
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const int64_t* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  throw ParameterError("parameter '" + name + "' is a " + ParamTypeName(spec(name).type) +
                       ", read as a double (a bug in the component)");
}

}  // namespace ssg
