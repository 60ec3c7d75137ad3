#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ssg/core.h"
#include "ssg/framework/component.h"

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

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    int64_t count = 100;
    double rate_hz = 100.0;
    int64_t payload_bytes = 64;
    int64_t wait_for_readers = 0;
    double wait_timeout_s = 10.0;
    std::string frame_id;

    template <typename Archive>
    void Describe(Archive* a);
  };

  SequenceSource();
  void OnConfigure() override;
  void OnActivate() override;

 private:
  void Tick();

  Output<ssg_core_Blob>* out_;
  std::vector<uint8_t> payload_;
  Params p_;
  int64_t sent_ = 0;
  int64_t activated_ns_ = 0;
  bool waiting_logged_ = false;
  bool done_ = false;
};

}  // namespace ssg::util
