#pragma once

#include <vector>

#include "ssg/framework/component.h"
#include "ssg/core.h"

namespace ssg::util {

/// Publishes numbered samples with a checkable payload at a fixed rate: the source of
/// the transport demo, tests and benchmarks.
///
/// Output `out` (ssg::core::Blob): header.seq counts from 0, header.stamp_ns is the
/// framework clock at publication, data[i] = (seq + i) mod 256.
/// Parameters: see README.md.
class SequenceSource final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kUtility;
  static constexpr const char* kDescription =
      "publishes numbered Blob samples with a checkable payload at a fixed rate";

  SequenceSource();
  void OnConfigure() override;
  void OnActivate() override;

 private:
  void Tick();

  Output<ssg_core_Blob>* out_;
  std::vector<uint8_t> payload_;
  int64_t count_ = 0;
  int64_t sent_ = 0;
  int64_t wait_for_readers_ = 0;
  double wait_timeout_s_ = 0;
  int64_t activated_ns_ = 0;
  bool waiting_logged_ = false;
  bool done_ = false;
  std::string frame_id_;
};

}  // namespace ssg::util
