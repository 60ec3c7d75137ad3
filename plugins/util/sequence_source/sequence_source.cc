#include "sequence_source.h"

#include "ssg/framework/registry.h"

namespace ssg::util {

SequenceSource::SequenceSource() {
  out_ = &DeclareOutput<ssg_core_Blob>("out", Qos::Reliable(100));
  DeclareInt("count", 100, 0, std::nullopt, "", "samples to publish, then stop the process; 0 = forever");
  DeclareDouble("rate_hz", 100.0, 0.01, 10000.0, "Hz", "publication rate");
  DeclareInt("payload_bytes", 64, 0, 64 << 20, "B", "payload size of each sample");
  DeclareInt("wait_for_readers", 0, 0, 1000, "",
             "hold publication until this many readers are matched");
  DeclareDouble("wait_timeout_s", 10.0, 0.0, 3600.0, "s",
                "give up (exit code 5) if the readers are not matched by then");
  DeclareString("frame_id", "", {}, "frame id written in each header");
}

void SequenceSource::OnConfigure() {
  count_ = parameters().GetInt("count");
  wait_for_readers_ = parameters().GetInt("wait_for_readers");
  wait_timeout_s_ = parameters().GetDouble("wait_timeout_s");
  frame_id_ = parameters().GetString("frame_id");
  payload_.resize(static_cast<size_t>(parameters().GetInt("payload_bytes")));
  DeclarePeriodic("publish", parameters().GetDouble("rate_hz"), [this] { Tick(); });
}

void SequenceSource::OnActivate() { activated_ns_ = NowNs(); }

void SequenceSource::Tick() {
  if (done_) return;
  if (out_->matched_readers() < wait_for_readers_) {
    if (!waiting_logged_) {
      Info("waiting for {} reader(s) on topic '{}'", wait_for_readers_, out_->topic());
      waiting_logged_ = true;
    }
    if (NowNs() - activated_ns_ > static_cast<int64_t>(wait_timeout_s_ * 1e9)) {
      done_ = true;
      RequestShutdown(5, fmt::format("only {} of {} reader(s) matched within {} s",
                                     out_->matched_readers(), wait_for_readers_, wait_timeout_s_));
    }
    return;
  }
  const uint32_t seq = static_cast<uint32_t>(sent_);
  for (size_t i = 0; i < payload_.size(); ++i) payload_[i] = static_cast<uint8_t>(seq + i);
  ssg_core_Blob msg{};
  dds::Borrow(msg.header.frame_id, frame_id_);
  dds::Borrow(msg.data, payload_);
  out_->Publish(msg);
  ++sent_;
  if (count_ > 0 && sent_ >= count_) {
    done_ = true;
    bool acked = out_->WaitForAcks(5.0);
    Info("published {} samples of {} B on topic '{}'{}", sent_, payload_.size(), out_->topic(),
         acked ? ", all acknowledged" : ", NOT all acknowledged within 5 s");
    RequestShutdown(0, "published all samples");
  }
}

}  // namespace ssg::util

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::util::SequenceSource>("ssg.util.sequence_source");
}
