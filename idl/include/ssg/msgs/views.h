#pragma once

// Typed views of the generated C message structs, so that plugins read C++ values and
// never a sequence's `_buffer` / `_length`: one decode per message type, which checks
// lengths, names and finiteness once and says what was wrong (header only; needs Eigen).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ssg/msgs/types.h"

namespace ssg::msgs {

/// The elements of a generated sequence field (`dds_sequence_*`): none when its
/// buffer is null, whatever its length says.
template <typename T>
class SeqView {
 public:
  SeqView(const T* data, size_t size) : data_(data), size_(data ? size : 0) {}
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](size_t i) const { return data_[i]; }

 private:
  const T* data_;
  size_t size_;
};

template <typename Seq>
auto View(const Seq& seq) {
  using T = std::remove_pointer_t<decltype(seq._buffer)>;
  return SeqView<const std::remove_const_t<T>>(seq._buffer, seq._length);
}

/// A generated string field as a std::string ("" for a null one).
inline std::string Text(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

/// A copy of a double sequence.
template <typename Seq>
std::vector<double> ToVector(const Seq& seq) {
  const auto v = View(seq);
  return std::vector<double>(v.begin(), v.end());
}

/// A decoded value or why the message could not be decoded.
template <typename T>
struct Decoded {
  std::optional<T> value;
  std::string error;  ///< empty when `value` is set
  explicit operator bool() const { return value.has_value(); }
  const T& operator*() const { return *value; }
  const T* operator->() const { return &*value; }
};

/// A joint state in the order of the joints the consumer knows.
struct JointStateValues {
  Eigen::VectorXd position_rad;
  Eigen::VectorXd velocity_radps;  ///< empty when the message carries none
  Eigen::VectorXd effort_nm;       ///< empty when the message carries none
  int64_t stamp_ns = 0;
};

namespace internal {
inline std::string NumberText(double v) { return std::isnan(v) ? "NaN" : fmt::format("{}", v); }

// For each entry of `names` (a message's), the index of that joint in `joint_names`;
// no names: the identity. Empty and `*error` set when the names are not all of the
// joints exactly once.
template <typename Names>
std::vector<size_t> IndexByName(const Names& names, const char* field,
                                const std::vector<std::string>& joint_names, std::string* error) {
  const size_t n = joint_names.size();
  std::vector<size_t> index(n);
  for (size_t i = 0; i < n; ++i) index[i] = i;
  if (names.empty()) return index;
  if (names.size() != n) {
    *error = fmt::format("{} has {} entries, expected {} or none (then the order is {})", field,
                         names.size(), n, fmt::join(joint_names, ", "));
    return {};
  }
  std::vector<bool> seen(n, false);
  for (size_t i = 0; i < n; ++i) {
    const std::string name = names[i] != nullptr ? std::string(names[i]) : std::string();
    size_t j = 0;
    while (j < n && joint_names[j] != name) ++j;
    if (j == n) {
      *error = fmt::format("{}[{}] '{}' is not a joint of the arm (known: {})", field, i, name,
                           fmt::join(joint_names, ", "));
      return {};
    }
    if (seen[j]) {
      *error = fmt::format("{}[{}] '{}' is repeated", field, i, name);
      return {};
    }
    seen[j] = true;
    index[i] = j;
  }
  return index;
}

// Places `in` (one value per joint, message order) into `*to` (joint order); an empty
// `in` leaves `*to` empty unless `required`. False and `*error` set on a wrong count
// or a value that is not finite.
inline bool PlaceByIndex(const SeqView<const double>& in, const std::string& field, bool required,
                         const std::vector<size_t>& index,
                         const std::vector<std::string>& joint_names, Eigen::VectorXd* to,
                         std::string* error) {
  const size_t n = joint_names.size();
  if (in.empty() && !required) return true;
  if (in.size() != n) {
    *error = fmt::format("{} has {} value(s), expected {}{} ({})", field, in.size(), n,
                         required ? "" : " or none", fmt::join(joint_names, ", "));
    return false;
  }
  to->resize(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(in[i])) {
      *error = fmt::format("{}[{}] ({}) is {}", field, i, joint_names[index[i]], NumberText(in[i]));
      return false;
    }
    (*to)[static_cast<Eigen::Index>(index[i])] = in[i];
  }
  return true;
}
}  // namespace internal

/// Decodes a JointState into the order of `joint_names`. Names in the message are
/// honoured in any order (ROS drivers do not promise the URDF's); a message without
/// names is taken in the order of `joint_names`. Refused, with the reason: a position
/// count other than joint_names.size(), names that are not all of them exactly once,
/// velocities or efforts that are neither absent nor one per joint, a value that is
/// not finite.
inline Decoded<JointStateValues> DecodeJointState(const ssg_msgs_JointState& msg,
                                                  const std::vector<std::string>& joint_names) {
  Decoded<JointStateValues> out;
  const std::vector<size_t> index =
      internal::IndexByName(View(msg.name), "name", joint_names, &out.error);
  if (!out.error.empty()) return out;
  JointStateValues v;
  v.stamp_ns = msg.header.stamp_ns;
  if (!internal::PlaceByIndex(View(msg.position_rad), "position_rad", true, index, joint_names,
                              &v.position_rad, &out.error) ||
      !internal::PlaceByIndex(View(msg.velocity_radps), "velocity_radps", false, index, joint_names,
                              &v.velocity_radps, &out.error) ||
      !internal::PlaceByIndex(View(msg.effort_nm), "effort_nm", false, index, joint_names,
                              &v.effort_nm, &out.error)) {
    return out;
  }
  out.value = std::move(v);
  return out;
}

/// One point of a joint trajectory, in the order of the joints the consumer knows.
struct JointTrajectoryPointValues {
  double time_s = 0;
  Eigen::VectorXd position_rad;
  Eigen::VectorXd velocity_radps;       ///< empty when the point carries none
  Eigen::VectorXd acceleration_radps2;  ///< empty when the point carries none
};

/// Decodes a JointTrajectory's points into the order of `joint_names`, with the same
/// rules for `joint_names` as DecodeJointState and for each point's positions,
/// velocities and accelerations; the error names the point. Times are not checked here
/// (the follower and the planner say what they need).
inline Decoded<std::vector<JointTrajectoryPointValues>> DecodeJointTrajectory(
    const ssg_msgs_JointTrajectory& msg, const std::vector<std::string>& joint_names) {
  Decoded<std::vector<JointTrajectoryPointValues>> out;
  const std::vector<size_t> index =
      internal::IndexByName(View(msg.joint_names), "joint_names", joint_names, &out.error);
  if (!out.error.empty()) return out;
  const auto points = View(msg.points);
  std::vector<JointTrajectoryPointValues> values(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const ssg_msgs_JointTrajectoryPoint& p = points[k];
    JointTrajectoryPointValues& v = values[k];
    v.time_s = p.time_from_start_ns * 1e-9;
    const std::string at = fmt::format("points[{}].", k);
    if (!internal::PlaceByIndex(View(p.position_rad), at + "position_rad", true, index, joint_names,
                                &v.position_rad, &out.error) ||
        !internal::PlaceByIndex(View(p.velocity_radps), at + "velocity_radps", false, index,
                                joint_names, &v.velocity_radps, &out.error) ||
        !internal::PlaceByIndex(View(p.acceleration_radps2), at + "acceleration_radps2", false,
                                index, joint_names, &v.acceleration_radps2, &out.error)) {
      return out;
    }
  }
  out.value = std::move(values);
  return out;
}

}  // namespace ssg::msgs
