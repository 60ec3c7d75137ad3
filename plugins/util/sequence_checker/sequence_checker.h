#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ssg/core.h"
#include "ssg/framework/component.h"

namespace ssg::util {

/// Receives the samples of a SequenceSource and checks that every one arrived, in
/// order, once, with an intact payload; reports latency. Stops the process when the
/// expected count arrived (exit code 0 if all was well, 3 if not) or at the timeout
/// (exit code 4).
///
/// Input `in` (ssg::core::Blob). Parameters: see README.md.
class SequenceChecker final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kUtility;
  static constexpr const char* kDescription =
      "checks that numbered Blob samples arrive complete, in order and intact; reports latency";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    int64_t expect = 100;
    double timeout_s = 30.0;
    bool verify_payload = true;

    template <typename Archive>
    void Describe(Archive* a);
  };

  SequenceChecker();
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;

 private:
  void OnSample(const ssg_core_Blob& msg);
  void Finish(const char* why);
  std::string Summary() const;

  Params p_;
  int64_t received_ = 0;
  int64_t out_of_order_ = 0;
  int64_t duplicates_ = 0;
  int64_t corrupted_ = 0;
  int64_t next_seq_ = 0;
  int64_t activated_ns_ = 0;
  bool finished_ = false;
  std::vector<double> latency_ms_;
};

}  // namespace ssg::util
