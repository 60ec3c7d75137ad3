#include "pcd_replay.h"

#include <algorithm>
#include <filesystem>

#include "ssg/framework/registry.h"
#include "ssg/perception/pcd_io.h"

namespace ssg::sensor {

template <typename Archive>
void PcdReplay::Params::Describe(Archive* a) {
  a->Visit("path", &path, {"a .pcd file or a folder of .pcd files (replayed in name order)"});
  a->Visit("rate_hz", &rate_hz, {"Hz", 0.01, 1000.0, "frame rate"});
  a->Visit("loop", &loop, {"start again after the last file; false: publish each file once"});
  a->Visit("exit_when_done", &exit_when_done,
           {"without loop: stop the process (exit 0) after the last file"});
  a->Visit("frame_id", &frame_id, {"frame of the clouds"});
  a->Visit("wait_for_readers", &wait_for_readers,
           {"", 0, 1000,
            "hold the replay until this many readers are matched (a volatile topic drops what "
            "is published before)"});
}

PcdReplay::PcdReplay() {
  out_ = &DeclareOutput<ssg_msgs_PointCloud>("cloud", Qos::Reliable(2));
  DeclareParams("", &p_);
}

void PcdReplay::OnConfigure() {
  namespace fs = std::filesystem;
  const std::string& path = p_.path;
  if (path.empty())
    throw ParameterError("ssg.sensor.pcd_replay: set 'path' to a .pcd file or folder");
  std::error_code ec;
  files_.clear();
  if (fs::is_directory(path, ec)) {
    for (const auto& e : fs::directory_iterator(path, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".pcd")
        files_.push_back(e.path().string());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) {
      throw ParameterError("ssg.sensor.pcd_replay: no .pcd files in folder '" + path + "'");
    }
  } else {
    files_.push_back(path);  // ReadPcd reports a missing file with its name
  }
  frames_.clear();
  for (const auto& f : files_) frames_.push_back(perception::ReadPcd(f));
  next_ = 0;
  done_ = false;
  shutdown_requested_ = false;
  Info("replaying {} file(s) from '{}' at {} Hz{}", files_.size(), path, p_.rate_hz,
       p_.loop ? ", looping" : "");
  DeclarePeriodic("replay", p_.rate_hz, [this] { Tick(); });
}

void PcdReplay::Tick() {
  if (done_) {
    // One period after the last frame, so that readers had the time to take it.
    if (p_.exit_when_done && !shutdown_requested_) {
      shutdown_requested_ = true;
      out_->WaitForAcks(5.0);
      RequestShutdown(0, "replayed every file");
    }
    return;
  }
  if (out_->matched_readers() < p_.wait_for_readers) return;
  perception::OrganizedCloud& f = frames_[next_];
  ssg_msgs_PointCloud msg{};
  dds::Borrow(msg.header.frame_id, p_.frame_id);
  msg.width = f.width;
  msg.height = f.height;
  dds::Borrow(msg.xyz_m, f.xyz_m);
  out_->Publish(msg);
  if (++next_ < frames_.size()) return;
  next_ = 0;
  if (p_.loop) return;
  done_ = true;
  Info("published all {} file(s) once", frames_.size());
}

}  // namespace ssg::sensor

SSG_REGISTER_PLUGINS(registry) { registry.Add<ssg::sensor::PcdReplay>("ssg.sensor.pcd_replay"); }
