#include "sequence_checker.h"

#include <algorithm>

#include "ssg/framework/registry.h"
#include "ssg/msgs/views.h"

namespace ssg::util {

template <typename Archive>
void SequenceChecker::Params::Describe(Archive* a) {
  a->Visit(
      "expect", &expect,
      {"", 0, std::nullopt, "samples to wait for, then stop the process; 0 = run until stopped"});
  a->Visit("timeout_s", &timeout_s,
           {"s", 0.0, 86400.0,
            "stop with exit code 4 if the samples have not all arrived by then; 0 = never"});
  a->Visit("verify_payload", &verify_payload,
           {"check data[i] == (seq + i) mod 256 in every sample"});
}

SequenceChecker::SequenceChecker() {
  DeclareInput<ssg_core_Blob>("in", Qos::Reliable(100),
                              [this](const ssg_core_Blob& m, const SampleInfo&) { OnSample(m); });
  DeclareParams("", &p_);
}

void SequenceChecker::OnConfigure() {
  latency_ms_.reserve(static_cast<size_t>(std::min<int64_t>(p_.expect, 1 << 20)));
  if (p_.timeout_s > 0) {
    DeclarePeriodic("timeout", 10.0, [this] {
      if (!finished_ && NowNs() - activated_ns_ > static_cast<int64_t>(p_.timeout_s * 1e9)) {
        Finish("timeout");
      }
    });
  }
}

void SequenceChecker::OnActivate() { activated_ns_ = NowNs(); }

void SequenceChecker::OnDeactivate() {
  if (!finished_) Info("{}", Summary());
}

void SequenceChecker::OnSample(const ssg_core_Blob& msg) {
  if (finished_) return;
  ++received_;
  latency_ms_.push_back(static_cast<double>(NowNs() - msg.header.stamp_ns) * 1e-6);
  const int64_t seq = msg.header.seq;
  if (seq < next_seq_) {
    ++duplicates_;
  } else {
    if (seq > next_seq_) ++out_of_order_;
    next_seq_ = seq + 1;
  }
  if (p_.verify_payload) {
    const auto data = msgs::View(msg.data);
    for (uint32_t i = 0; i < data.size(); ++i) {
      if (data[i] != static_cast<uint8_t>(msg.header.seq + i)) {
        ++corrupted_;
        break;
      }
    }
  }
  if (p_.expect > 0 && received_ >= p_.expect) Finish("received all");
}

std::string SequenceChecker::Summary() const {
  std::vector<double> l = latency_ms_;
  std::string lat = "no samples";
  if (!l.empty()) {
    std::sort(l.begin(), l.end());
    auto q = [&](double p) { return l[std::min(l.size() - 1, static_cast<size_t>(p * l.size()))]; };
    lat = fmt::format("latency median {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms", q(0.5), q(0.99),
                      l.back());
  }
  const int64_t lost =
      p_.expect > 0 ? std::max<int64_t>(0, p_.expect - (received_ - duplicates_)) : 0;
  return fmt::format(
      "received {}{} samples: {} lost, {} out of order, {} duplicated, {} corrupted; {}", received_,
      p_.expect > 0 ? fmt::format("/{}", p_.expect) : "", lost, out_of_order_, duplicates_,
      corrupted_, lat);
}

void SequenceChecker::Finish(const char* why) {
  finished_ = true;
  const bool timeout = std::string(why) == "timeout";
  const bool ok = !timeout && out_of_order_ == 0 && duplicates_ == 0 && corrupted_ == 0;
  Info("{}", Summary());
  if (timeout) {
    RequestShutdown(4, fmt::format("timed out after {} s with {} of {} samples", p_.timeout_s,
                                   received_, p_.expect));
  } else {
    RequestShutdown(ok ? 0 : 3, ok ? "all samples arrived in order and intact" : "sequence errors");
  }
}

}  // namespace ssg::util

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::util::SequenceChecker>("ssg.util.sequence_checker");
}
