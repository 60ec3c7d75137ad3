#pragma once

#include "ssg/framework/component.h"
#include "ssg/core.h"

namespace ssg::util {

/// Forwards every Blob from `in` to `out` unchanged (seq, stamp and payload kept, so the
/// latency measured downstream covers both hops); counts what it forwarded.
class Relay final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kUtility;
  static constexpr const char* kDescription = "forwards Blob samples from one topic to another";

  Relay();
  void OnDeactivate() override;

 private:
  Output<ssg_core_Blob>* out_;
};

}  // namespace ssg::util
