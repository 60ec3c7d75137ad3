#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"

namespace ssg::util {

/// Prints the detected objects of each frame (boxes in the base frame) and, at the
/// end, how stable the detections were; stops the process after `expect_frames`.
///
/// Input `objects` (ssg::msgs::DetectedObjects). Parameters: see README.md.
class ObjectLogger final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kUtility;
  static constexpr const char* kDescription =
      "prints detected objects per frame and a summary; stops after a number of frames";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    int64_t expect_frames = 10;
    int64_t print_every = 1;
    double timeout_s = 30.0;

    template <typename Archive>
    void Describe(Archive* a);
  };

  ObjectLogger();
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;

 private:
  void OnObjects(const msgs::DetectedObjects& m);
  void Finish(int code, const std::string& why);

  Params p_;
  int64_t frames_ = 0;
  int64_t activated_ns_ = 0;
  bool finished_ = false;
  std::vector<size_t> counts_;
  std::vector<double> latency_ms_;
};

}  // namespace ssg::util
