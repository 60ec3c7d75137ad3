#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ssg/framework/parameters.h"
#include "ssg/param_fields.h"

namespace ssg {

namespace internal {
// A fixed-size column vector of doubles with operator[] (Eigen::Vector3d and the like),
// recognised without including Eigen.
template <typename T, typename = void>
struct IsFixedDoubleVector : std::false_type {};
template <typename T>
struct IsFixedDoubleVector<
    T, std::void_t<decltype(T::RowsAtCompileTime), decltype(T::ColsAtCompileTime),
                   typename T::Scalar>>
    : std::bool_constant<(T::RowsAtCompileTime > 0) && T::ColsAtCompileTime == 1 &&
                         std::is_same_v<typename T::Scalar, double>> {};
template <typename T>
struct IsDoubleArray : std::false_type {};
template <size_t N>
struct IsDoubleArray<std::array<double, N>> : std::true_type {};
}  // namespace internal

/// Walks a parameter struct's Describe() (ssg/param_fields.h) either to declare one
/// parameter per field in a ParameterSet, with the field's current value as default, or
/// to copy the set's current values back into the fields. Nested structs add their
/// name and '_' to the prefix of their fields' names; an empty name adds nothing.
///
/// Field types: bool, any integer (an int parameter, range-checked against the type),
/// float/double, std::string, std::vector<double> (any length), and fixed-length lists
/// of doubles (std::array<double, N>, Eigen::Vector3d and other fixed column vectors).
class ParamArchive {
 public:
  enum class Mode { kDeclare, kLoad };

  ParamArchive(Mode mode, ParameterSet* set, std::string prefix)
      : mode_(mode), set_(set), prefix_(std::move(prefix)) {}

  /// A field: declares it or loads it.
  template <typename T>
  void Visit(const char* name, T* field, const FieldInfo& info) {
    const std::string full = Join(name);
    if (mode_ == Mode::kDeclare) {
      set_->Declare(MakeSpec(full, *field, info));
    } else {
      Load(full, field);
    }
  }

  /// A nested parameter struct (one with its own Describe()).
  template <typename T>
  void Visit(const char* name, T* nested) {
    ParamArchive inner(mode_, set_, Join(name));
    nested->Describe(&inner);
  }

 private:
  std::string Join(const char* name) const {
    const std::string n = name;
    if (n.empty()) return prefix_;
    return prefix_.empty() ? n : prefix_ + "_" + n;
  }

  template <typename T>
  static ParamSpec MakeSpec(const std::string& name, const T& value, const FieldInfo& info) {
    ParamSpec s;
    s.name = name;
    s.min = info.min;
    s.max = info.max;
    s.unit = info.unit;
    s.description = info.description;
    s.choices = info.choices;
    s.cell = info.cell;
    if constexpr (std::is_same_v<T, bool>) {
      s.type = ParamType::kBool;
      s.default_value = value;
    } else if constexpr (std::is_integral_v<T>) {
      s.type = ParamType::kInt;
      s.default_value = static_cast<int64_t>(value);
      // The declared range never exceeds what the field can hold.
      const double lo = static_cast<double>(std::numeric_limits<T>::min());
      const double hi = static_cast<double>(std::numeric_limits<T>::max());
      if (!s.min || *s.min < lo) s.min = lo;
      if (sizeof(T) < sizeof(int64_t) && (!s.max || *s.max > hi)) s.max = hi;
    } else if constexpr (std::is_floating_point_v<T>) {
      s.type = ParamType::kDouble;
      s.default_value = static_cast<double>(value);
    } else if constexpr (std::is_same_v<T, std::string>) {
      s.type = ParamType::kString;
      s.default_value = value;
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      s.type = ParamType::kDoubleList;
      s.default_value = value;
    } else if constexpr (internal::IsDoubleArray<T>::value ||
                         internal::IsFixedDoubleVector<T>::value) {
      s.type = ParamType::kDoubleList;
      const size_t n = static_cast<size_t>(value.size());
      std::vector<double> v(n);
      for (size_t i = 0; i < n; ++i) v[i] = value[i];
      s.default_value = std::move(v);
      s.list_size = n;
    } else {
      static_assert(sizeof(T) == 0, "ParamArchive: unsupported parameter field type");
    }
    return s;
  }

  template <typename T>
  void Load(const std::string& name, T* field) const {
    if constexpr (std::is_same_v<T, bool>) {
      *field = set_->GetBool(name);
    } else if constexpr (std::is_integral_v<T>) {
      *field = static_cast<T>(set_->GetInt(name));
    } else if constexpr (std::is_floating_point_v<T>) {
      *field = static_cast<T>(set_->GetDouble(name));
    } else if constexpr (std::is_same_v<T, std::string>) {
      *field = set_->GetString(name);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      *field = set_->GetDoubleList(name);
    } else {
      const std::vector<double>& v = set_->GetDoubleList(name);
      for (size_t i = 0; i < v.size(); ++i) (*field)[i] = v[i];
    }
  }

  Mode mode_;
  ParameterSet* set_;
  std::string prefix_;
};

}  // namespace ssg
