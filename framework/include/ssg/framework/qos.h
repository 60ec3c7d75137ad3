#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ssg {

/// Quality of service of a port, the subset of DDS QoS the pipeline needs.
/// Declared in code per port; a deployment may override it per component and port.
struct Qos {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };

  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  /// History: keep the last `depth` samples per writer or reader; 0 keeps all.
  int32_t depth = 10;
  /// [s] a writer promises a sample at least this often, a reader asks for it;
  /// 0 means no deadline.
  double deadline_s = 0.0;

  /// Streams of measurements where only the newest matters (depth 1, best effort).
  static Qos Sensor() { return Qos{Reliability::kBestEffort, Durability::kVolatile, 1, 0.0}; }
  /// Commands and events: reliable, keep `depth`.
  static Qos Reliable(int32_t depth = 10) {
    return Qos{Reliability::kReliable, Durability::kVolatile, depth, 0.0};
  }
  /// State a late joiner must see: reliable, transient-local, last value.
  static Qos Latched() { return Qos{Reliability::kReliable, Durability::kTransientLocal, 1, 0.0}; }

  bool operator==(const Qos& o) const {
    return reliability == o.reliability && durability == o.durability && depth == o.depth &&
           deadline_s == o.deadline_s;
  }
};

/// "reliable, volatile, depth 10, no deadline".
std::string ToString(const Qos& qos);

/// Why a writer with `offered` QoS cannot serve a reader that `requested` it, following
/// DDS's request-vs-offered rules (reliability, durability, deadline). Empty if compatible.
std::vector<std::string> QosIncompatibilities(const Qos& offered, const Qos& requested);

}  // namespace ssg
