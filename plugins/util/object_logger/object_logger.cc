#include "object_logger.h"

#include <algorithm>
#include <cmath>

#include "ssg/framework/registry.h"
#include "ssg/msgs/views.h"

namespace ssg::util {
namespace {

// Yaw of a box about the table normal, from its orientation quaternion.
double YawDeg(const msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)) * 180.0 /
         M_PI;
}

}  // namespace

template <typename Archive>
void ObjectLogger::Params::Describe(Archive* a) {
  a->Visit("expect_frames", &expect_frames,
           {"", 0, std::nullopt,
            "frames to print, then stop the process with 0; 0 = run until stopped"});
  a->Visit("print_every", &print_every, {"", 1, 100000, "print one frame in this many"});
  a->Visit("timeout_s", &timeout_s,
           {"s", 0.0, 86400.0,
            "stop with exit code 4 if the frames have not arrived by then; 0 = never"});
}

ObjectLogger::ObjectLogger() {
  DeclareInput<msgs::DetectedObjects>(
      "objects", Qos::Reliable(10),
      [this](const msgs::DetectedObjects& m, const SampleInfo&) { OnObjects(m); });
  DeclareParams("", &p_);
}

void ObjectLogger::OnConfigure() {
  if (p_.timeout_s > 0) {
    DeclarePeriodic("timeout", 10.0, [this] {
      if (!finished_ && NowNs() - activated_ns_ > static_cast<int64_t>(p_.timeout_s * 1e9)) {
        Finish(4, fmt::format("only {} of {} frames within {} s", frames_, p_.expect_frames,
                              p_.timeout_s));
      }
    });
  }
}

void ObjectLogger::OnActivate() { activated_ns_ = NowNs(); }

void ObjectLogger::OnDeactivate() {
  if (!finished_ && frames_ > 0) Finish(0, "stopped");
}

void ObjectLogger::OnObjects(const msgs::DetectedObjects& m) {
  if (finished_) return;
  ++frames_;
  const auto objects = msgs::View(m.objects);
  const size_t n = objects.size();
  counts_.push_back(n);
  // Stamp of the camera frame the boxes came from: sensing-to-detection latency.
  latency_ms_.push_back(static_cast<double>(NowNs() - m.header.stamp_ns) * 1e-6);
  if ((frames_ - 1) % p_.print_every == 0) {
    std::string line =
        fmt::format("frame {} (seq {}, {:.1f} ms after capture): {} object(s) in '{}'", frames_,
                    m.header.seq, latency_ms_.back(), n, msgs::Text(m.header.frame_id));
    for (const msgs::OrientedBox& b : objects) {
      line += fmt::format(
          "\n    #{}: w {:.3f} l {:.3f} h {:.3f} m at x {:.3f} y {:.3f} z {:.3f} m, yaw {:.1f} "
          "deg, {} points",
          b.id, b.w_m, b.l_m, b.h_m, b.pose.position_m.x, b.pose.position_m.y, b.pose.position_m.z,
          YawDeg(b.pose.orientation), b.point_count);
    }
    Info("{}", line);
  }
  if (p_.expect_frames > 0 && frames_ >= p_.expect_frames) Finish(0, "printed all frames");
}

void ObjectLogger::Finish(int code, const std::string& why) {
  finished_ = true;
  std::string summary = fmt::format("{} frame(s)", frames_);
  if (!counts_.empty()) {
    auto [lo, hi] = std::minmax_element(counts_.begin(), counts_.end());
    std::vector<double> l = latency_ms_;
    std::sort(l.begin(), l.end());
    summary += fmt::format(", {} to {} objects per frame, latency median {:.1f} ms, max {:.1f} ms",
                           *lo, *hi, l[l.size() / 2], l.back());
  }
  Info("{}", summary);
  RequestShutdown(code, why);
}

}  // namespace ssg::util

SSG_REGISTER_PLUGINS(registry) { registry.Add<ssg::util::ObjectLogger>("ssg.util.object_logger"); }
