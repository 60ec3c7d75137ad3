#include "ssg/framework/qos.h"

#include <fmt/format.h>

namespace ssg {

std::string ToString(const Qos& q) {
  std::string depth = q.depth == 0 ? "keep all" : fmt::format("depth {}", q.depth);
  std::string deadline =
      q.deadline_s > 0 ? fmt::format("deadline {} s", q.deadline_s) : std::string("no deadline");
  return fmt::format("{}, {}, {}, {}",
                     q.reliability == Qos::Reliability::kReliable ? "reliable" : "best_effort",
                     q.durability == Qos::Durability::kVolatile ? "volatile" : "transient_local",
                     depth, deadline);
}

std::vector<std::string> QosIncompatibilities(const Qos& offered, const Qos& requested) {
  std::vector<std::string> why;
  // DDS request-vs-offered: the writer must offer at least what the reader requests.
  if (requested.reliability == Qos::Reliability::kReliable &&
      offered.reliability == Qos::Reliability::kBestEffort) {
    why.push_back("reliability: the reader requests reliable, the writer offers best_effort");
  }
  if (requested.durability == Qos::Durability::kTransientLocal &&
      offered.durability == Qos::Durability::kVolatile) {
    why.push_back(
        "durability: the reader requests transient_local, the writer offers volatile");
  }
  if (requested.deadline_s > 0 &&
      (offered.deadline_s <= 0 || offered.deadline_s > requested.deadline_s)) {
    why.push_back(fmt::format(
        "deadline: the reader requests a sample every {} s, the writer offers {}",
        requested.deadline_s,
        offered.deadline_s > 0 ? fmt::format("every {} s", offered.deadline_s) : "no deadline"));
  }
  return why;
}

}  // namespace ssg
