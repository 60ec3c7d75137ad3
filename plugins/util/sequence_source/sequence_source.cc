#include "sequence_source.h"

#include "ssg/framework/registry.h"

namespace ssg::util {

template <typename Archive>
void SequenceSource::Params::Describe(Archive* a) {
  a->Visit("count", &count,
           {"", 0, std::nullopt,
            "samples to publish, then stop the process (exit code 0); 0 = forever"});
  a->Visit("rate_hz", &rate_hz, {"Hz", 0.01, 10000.0, "publication rate"});
  a->Visit("payload_bytes", &payload_bytes, {"B", 0, 64 << 20, "payload size of each sample"});
  a->Visit("wait_for_readers", &wait_for_readers,
           {"", 0, 1000, "hold publication until this many readers are matched"});
  a->Visit("wait_timeout_s", &wait_timeout_s,
           {"s", 0.0, 3600.0, "give up (exit code 5) if the readers are not matched by then"});
  a->Visit("frame_id", &frame_id, {"frame id written in each header"});
}

SequenceSource::SequenceSource() {
  out_ = &DeclareOutput<ssg_core_Blob>("out", Qos::Reliable(100));
  DeclareParams("", &p_);
}

void SequenceSource::OnConfigure() {
  payload_.resize(static_cast<size_t>(p_.payload_bytes));
  DeclarePeriodic("publish", p_.rate_hz, [this] { Tick(); });
}

void SequenceSource::OnActivate() { activated_ns_ = NowNs(); }

void SequenceSource::Tick() {
  if (done_) return;
  if (out_->matched_readers() < p_.wait_for_readers) {
    if (!waiting_logged_) {
      Info("waiting for {} reader(s) on topic '{}'", p_.wait_for_readers, out_->topic());
      waiting_logged_ = true;
    }
    if (NowNs() - activated_ns_ > static_cast<int64_t>(p_.wait_timeout_s * 1e9)) {
      done_ = true;
      RequestShutdown(
          5, fmt::format("only {} of {} reader(s) matched within {} s", out_->matched_readers(),
                         p_.wait_for_readers, p_.wait_timeout_s));
    }
    return;
  }
  const uint32_t seq = static_cast<uint32_t>(sent_);
  for (size_t i = 0; i < payload_.size(); ++i) payload_[i] = static_cast<uint8_t>(seq + i);
  ssg_core_Blob msg{};
  dds::Borrow(msg.header.frame_id, p_.frame_id);
  dds::Borrow(msg.data, payload_);
  out_->Publish(msg);
  ++sent_;
  if (p_.count > 0 && sent_ >= p_.count) {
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
