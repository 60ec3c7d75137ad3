#pragma once

// Shared by the tabletop plugin's tests: the boxes of a DetectedObjects message, and a
// test component that keeps every message it receives over DDS and stops the process
// after `stop_after`.

#include <string>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"

namespace ssg::tabletop_test {

struct Box {
  double x, y, z, w, l, h;
  uint32_t points;
};

inline std::vector<Box> ToBoxes(const ssg_msgs_DetectedObjects& m) {
  std::vector<Box> boxes;
  for (uint32_t i = 0; i < m.objects._length; ++i) {
    const auto& b = m.objects._buffer[i];
    boxes.push_back({b.pose.position_m.x, b.pose.position_m.y, b.pose.position_m.z, b.w_m, b.l_m,
                     b.h_m, b.point_count});
  }
  return boxes;
}

class Collector final : public Component {
 public:
  explicit Collector(size_t stop_after) {
    DeclareInput<ssg_msgs_DetectedObjects>(
        "objects", Qos::Reliable(10),
        [this, stop_after](const ssg_msgs_DetectedObjects& m, const SampleInfo&) {
          frame_id = m.header.frame_id != nullptr ? m.header.frame_id : "";
          messages.push_back(ToBoxes(m));
          if (messages.size() >= stop_after) RequestShutdown(0, "collected");
        });
  }
  std::vector<std::vector<Box>> messages;
  std::string frame_id;
};

}  // namespace ssg::tabletop_test
