#pragma once

#include <string>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"
#include "ssg/perception/depth_camera.h"

namespace ssg::sensor {

/// Replays recorded depth frames from .pcd files (ASCII or binary): one file, or every
/// .pcd of a folder in name order, at a fixed rate, looping or once. Every file is read
/// and checked at configure time, so a missing, truncated or malformed file fails the
/// start with its name and the problem, never mid-run.
///
/// Output `cloud` (ssg::msgs::PointCloud): the frames as recorded (organized if the
/// file is), frame `frame_id`.
/// Parameters: see README.md.
class PcdReplay final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kSensor;
  static constexpr const char* kDescription =
      "replays .pcd files (ASCII/binary) or a folder of them at a given rate, looping or once";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    std::string path;
    double rate_hz = 30.0;
    bool loop = true;
    bool exit_when_done = false;
    std::string frame_id = "camera_depth_optical_frame";
    int wait_for_readers = 0;

    template <typename Archive>
    void Describe(Archive* a);
  };

  PcdReplay();
  void OnConfigure() override;

 private:
  void Tick();

  Output<ssg_msgs_PointCloud>* out_;
  std::vector<std::string> files_;
  std::vector<perception::OrganizedCloud> frames_;
  Params p_;
  bool done_ = false, shutdown_requested_ = false;
  size_t next_ = 0;
};

}  // namespace ssg::sensor
