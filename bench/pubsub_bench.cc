// Pub/sub through the framework (Component ports run by an ssg::Executor) against the
// raw Cyclone C API with the same participants' configuration, payloads and QoS.
//
//   BM_Latency/<impl>/<placement>/<payload>     round trip ping -> pong, time per round trip
//   BM_Throughput/<impl>/<placement>/<payload>  reliable stream, time per batch of samples
//
// impl: raw | framework (both ends of the same kind); placement: same_process (the
// passive end on a thread) | cross_process (in a child process). See README.md.

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_payload.h"
#include "bench_peers.h"
#include "ssg/framework/clock.h"
#include "ssg/framework/component.h"
#include "ssg/framework/dds.h"
#include "ssg/framework/executor.h"
#include "ssg/framework/log.h"

namespace ssg::bench {
namespace {

// Until the first answer: discovery across processes takes a few hundred ms.
constexpr int64_t kSyncTimeoutNs = 20'000'000'000;
// Between two probes while syncing.
constexpr int64_t kProbeIntervalNs = 100'000'000;
// Longest wait for one round trip or one batch once synced.
constexpr int64_t kIterationTimeoutNs = 10'000'000'000;
// Longest wait in one waitset call: how often the peer's health is checked.
constexpr int64_t kPollSliceNs = 100'000'000;

int64_t MonoNs() { return Clock::MonotonicNowNs(); }

uint32_t g_domain_id = 0;
int g_run_counter = 0;

struct Plan {
  int latency_iterations;
  int latency_warmup;
  int throughput_batch;  // samples per iteration
  int throughput_iterations;
};

// Sized for about 1 s per benchmark run on the 2-core reference machine, so that five
// repetitions of all 24 benchmarks take about 2.5 minutes.
Plan PlanFor(const PayloadCase& c, bool cross_process) {
  if (c.kind == MessageKind::kPointCloud) {
    return cross_process ? Plan{60, 3, 4, 60} : Plan{200, 5, 4, 150};
  }
  return cross_process ? Plan{10000, 500, 1000, 150} : Plan{20000, 500, 1000, 150};
}

// Topic prefix unique per run, so that runs (and tests running in parallel on
// other domains) never see each other's samples.
std::string NextPrefix(const char* what, Impl impl, bool cross_process, const PayloadCase& c) {
  return fmt::format("bench/{}_{}_{}_{}_p{}_r{}", what, ImplName(impl), cross_process ? "xp" : "sp",
                     c.name, getpid(), ++g_run_counter);
}

void ReportLatency(benchmark::State& state, std::vector<double> rtts_s) {
  if (rtts_s.empty()) return;
  std::sort(rtts_s.begin(), rtts_s.end());
  auto at = [&](double q) {
    return rtts_s[std::min(rtts_s.size() - 1, static_cast<size_t>(q * rtts_s.size()))] * 1e6;
  };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
}

void ReportThroughput(benchmark::State& state, const PayloadCase& c, int64_t samples,
                      double seconds) {
  if (samples <= 0 || seconds <= 0) return;
  state.counters["samples_per_s"] = static_cast<double>(samples) / seconds;
  state.counters["MB_per_s"] = static_cast<double>(samples) * c.bytes / seconds / 1e6;
}

// =======================================================================================
// Raw Cyclone: the active end on the benchmark thread, written as a raw Cyclone user
// would: a participant (through ssg::dds::Participant, for the framework's loopback-only
// configuration), dds_create_topic/writer/reader, a waitset on a read condition, loaned
// dds_take in batches of kTakeBatch (as the executor), dds_write.

enum class WaitResult { kOk, kTimeout, kPeerGone };

template <typename W, typename R>
class RawClient {
 public:
  RawClient(const std::string& out_topic, const Qos& out_qos, const std::string& in_topic,
            const Qos& in_qos)
      : participant_(g_domain_id) {
    const dds_entity_t p = participant_.get();
    out_topic_ = dds::Entity(dds::Check(dds_create_topic(p, dds::MessageTraits<W>::descriptor(),
                                                         out_topic.c_str(), nullptr, nullptr),
                                        "dds_create_topic " + out_topic));
    in_topic_ = dds::Entity(dds::Check(dds_create_topic(p, dds::MessageTraits<R>::descriptor(),
                                                        in_topic.c_str(), nullptr, nullptr),
                                       "dds_create_topic " + in_topic));
    dds::QosHandle wq(out_qos);
    dds::QosHandle rq(in_qos);
    writer_ = dds::Entity(
        dds::Check(dds_create_writer(p, out_topic_.get(), wq.get(), nullptr), "dds_create_writer"));
    reader_ = dds::Entity(
        dds::Check(dds_create_reader(p, in_topic_.get(), rq.get(), nullptr), "dds_create_reader"));
    waitset_ = dds::Entity(dds::Check(dds_create_waitset(p), "dds_create_waitset"));
    condition_ = dds::Entity(dds::Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                                        "dds_create_readcondition"));
    dds::Check(dds_waitset_attach(waitset_.get(), condition_.get(), 0), "dds_waitset_attach");
  }

  void Write(const W& msg) { dds::Check(dds_write(writer_.get(), &msg), "dds_write"); }

  /// Takes every sample that arrives and hands it to `on_sample` (as the executor
  /// dispatches them) until `done()`, for at most `timeout_ns`.
  template <typename OnSample, typename Done>
  WaitResult WaitUntil(OnSample&& on_sample, Done&& done, int64_t timeout_ns, const Peer& peer) {
    const int64_t deadline = MonoNs() + timeout_ns;
    void* samples[kTakeBatch];
    dds_sample_info_t infos[kTakeBatch];
    dds_attach_t triggered[1];
    while (!done()) {
      const int64_t left = deadline - MonoNs();
      if (left <= 0) return WaitResult::kTimeout;
      if (!peer.alive()) return WaitResult::kPeerGone;
      dds::Check(dds_waitset_wait(waitset_.get(), triggered, 1, std::min(left, kPollSliceNs)),
                 "dds_waitset_wait");
      for (;;) {
        samples[0] = nullptr;
        const dds_return_t n = dds_take(reader_.get(), samples, infos, kTakeBatch, kTakeBatch);
        if (n <= 0) break;
        for (dds_return_t i = 0; i < n; ++i) {
          if (infos[i].valid_data) on_sample(*static_cast<const R*>(samples[i]));
        }
        dds_return_loan(reader_.get(), samples, n);
        if (n < kTakeBatch) break;
      }
    }
    return WaitResult::kOk;
  }

 private:
  dds::Participant participant_;  // first: deleted last
  dds::Entity out_topic_;
  dds::Entity in_topic_;
  dds::Entity writer_;
  dds::Entity reader_;
  dds::Entity waitset_;
  dds::Entity condition_;
};

std::string WaitError(WaitResult r, const Peer& peer, const char* what) {
  if (r == WaitResult::kPeerGone) return fmt::format("{}: {}", what, peer.error());
  return fmt::format("{}: timed out", what);
}

// Probes until the peer answers, waiting longer after each unanswered probe (a first
// large sample may take more than one interval); false after kSyncTimeoutNs or if the
// peer is gone.
bool RawSync(const std::function<WaitResult(int64_t)>& probe, const Peer& peer,
             std::string* error) {
  const int64_t deadline = MonoNs() + kSyncTimeoutNs;
  int64_t interval = kProbeIntervalNs;
  while (MonoNs() < deadline) {
    const WaitResult r = probe(interval);
    if (r == WaitResult::kOk) return true;
    if (r == WaitResult::kPeerGone) {
      *error = WaitError(r, peer, "sync");
      return false;
    }
    interval = std::min<int64_t>(2 * interval, 1'000'000'000);
  }
  *error = fmt::format("the peer did not answer within {} s", kSyncTimeoutNs / 1'000'000'000);
  return false;
}

template <typename T>
void RawLatency(benchmark::State& state, const PayloadCase& c, const Plan& plan, const Peer& peer,
                const std::string& prefix) {
  RawClient<T, T> client(PingTopic(prefix), LatencyQos(), PongTopic(prefix), LatencyQos());
  OwnedMessage<T> ping(c);
  uint32_t seq = 0;
  // When the answer was seen: as the framework's callback starts, before the loan is
  // given back.
  int64_t answered_ns = 0;
  // Answers to pings from `oldest` on are accepted: while syncing, any probe's answer.
  auto round_trip = [&](int64_t timeout_ns, uint32_t oldest) {
    ping.msg().header.seq = ++seq;
    ping.msg().header.stamp_ns = Clock::WallNowNs();
    client.Write(ping.msg());
    const uint32_t newest = seq;
    if (oldest == 0) oldest = newest;
    bool answered = false;
    return client.WaitUntil(
        [&](const T& s) {
          if (!answered && s.header.seq >= oldest && s.header.seq <= newest) {
            answered = true;
            answered_ns = MonoNs();
          }
        },
        [&] { return answered; }, timeout_ns, peer);
  };

  std::string error;
  if (!RawSync([&](int64_t interval) { return round_trip(interval, 1); }, peer, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  for (int i = 0; i < plan.latency_warmup; ++i) {
    if (WaitResult r = round_trip(kIterationTimeoutNs, 0); r != WaitResult::kOk) {
      state.SkipWithError(WaitError(r, peer, "warm-up").c_str());
      return;
    }
  }
  std::vector<double> rtts;
  rtts.reserve(static_cast<size_t>(state.max_iterations));
  for (auto _ : state) {
    const int64_t t0 = MonoNs();
    const WaitResult r = round_trip(kIterationTimeoutNs, 0);
    const double dt = (answered_ns - t0) * 1e-9;
    if (r != WaitResult::kOk) {
      state.SkipWithError(WaitError(r, peer, "round trip").c_str());
      break;
    }
    state.SetIterationTime(dt);
    rtts.push_back(dt);
  }
  ReportLatency(state, std::move(rtts));
}

template <typename T>
void RawThroughput(benchmark::State& state, const PayloadCase& c, const Plan& plan,
                   const Peer& peer, const std::string& prefix) {
  RawClient<T, ssg_core_Blob> client(DataTopic(prefix), DataQos(), AckTopic(prefix), AckQos());
  OwnedMessage<T> sample(c);
  uint32_t seq = 0;
  std::deque<uint32_t> pending;  // marker seqs of the batches in flight
  auto send = [&](int n) {
    for (int i = 0; i < n; ++i) {
      sample.msg().header.seq = ++seq;
      sample.msg().header.stamp_ns = Clock::WallNowNs();
      SetMark(sample.msg().header, i == n - 1);
      client.Write(sample.msg());
    }
    pending.push_back(seq);
  };
  // Acknowledgements in the order they came: (sink's count, when taken).
  std::deque<std::pair<int64_t, int64_t>> acks;
  bool syncing = true;
  auto on_ack = [&](const ssg_core_Blob& ack) {
    if (pending.empty()) return;
    if (syncing) {
      // The answer to any probe will do.
      if (std::find(pending.begin(), pending.end(), ack.header.seq) == pending.end()) return;
      pending.clear();
    } else {
      if (ack.header.seq != pending.front()) return;
      pending.pop_front();
    }
    acks.emplace_back(ack.header.stamp_ns, MonoNs());
  };
  auto wait_ack = [&](int64_t timeout_ns) {
    return client.WaitUntil(
        on_ack, [&] { return !acks.empty(); }, timeout_ns, peer);
  };

  std::string error;
  const bool synced = RawSync(
      [&](int64_t interval) {
        send(1);
        return wait_ack(interval);
      },
      peer, &error);
  syncing = false;
  pending.clear();
  acks.clear();
  if (!synced) {
    state.SkipWithError(error.c_str());
    return;
  }
  // Two batches in flight: while the sink works through one, the next is being written,
  // so that the time between two acknowledgements is the steady-state time of a batch.
  send(plan.throughput_batch);
  send(plan.throughput_batch);
  if (WaitResult r = wait_ack(kIterationTimeoutNs); r != WaitResult::kOk) {
    state.SkipWithError(WaitError(r, peer, "warm-up batch").c_str());
    return;
  }
  int64_t last_count = acks.front().first;
  int64_t last_ns = acks.front().second;
  acks.pop_front();
  const int64_t start_ns = last_ns;
  int64_t samples = 0;
  for (auto _ : state) {
    send(plan.throughput_batch);
    if (WaitResult r = wait_ack(kIterationTimeoutNs); r != WaitResult::kOk) {
      state.SkipWithError(WaitError(r, peer, "batch").c_str());
      break;
    }
    const auto [count, now] = acks.front();
    acks.pop_front();
    if (count - last_count != plan.throughput_batch) {
      state.SkipWithError(fmt::format("the sink received {} samples of a batch of {}",
                                      count - last_count, plan.throughput_batch)
                              .c_str());
      break;
    }
    state.SetIterationTime((now - last_ns) * 1e-9);
    samples += plan.throughput_batch;
    last_ns = now;
    last_count = count;
  }
  const double seconds = (last_ns - start_ns) * 1e-9;
  // The last batch in flight, so that the writer is deleted with nothing unacknowledged.
  acks.clear();
  if (!pending.empty()) wait_ack(kIterationTimeoutNs);
  if (!state.error_occurred()) ReportThroughput(state, c, samples, seconds);
}

// =======================================================================================
// Framework: the active end is a Component run by an Executor on the benchmark thread;
// the measured loop lives in its input callback (state.KeepRunning() there), so that a
// round trip is Output::Publish -> ... -> executor dispatch of the answer, exactly what
// a component sees.

// Common part of the two active components: sync probes and the watchdog on a 20 Hz
// periodic (as a component would have one), the failure report.
class ActiveComponent : public Component {
 public:
  const std::string& error() const { return error_; }

 protected:
  ActiveComponent(benchmark::State* state, const Peer* peer) : state_(state), peer_(peer) {
    DeclarePeriodic("watchdog", 20.0, [this] { Watchdog(); });
  }

  virtual void Probe() = 0;

  void Fail(const std::string& why) {
    if (!error_.empty()) return;
    error_ = why;
    RequestShutdown(3, why);
  }
  void Progress() { last_progress_ns_ = MonoNs(); }
  void SentProbe() { last_probe_ns_ = MonoNs(); }

  void OnActivate() override {
    synced_ = false;
    sync_start_ns_ = MonoNs();
    Progress();
    Probe();
    SentProbe();
  }

  benchmark::State* state_;
  const Peer* peer_;
  bool synced_ = false;
  bool done_ = false;

 private:
  void Watchdog() {
    if (done_ || !error_.empty()) return;
    const int64_t now = MonoNs();
    if (!peer_->alive()) return Fail(peer_->error());
    if (!synced_) {
      if (now - sync_start_ns_ > kSyncTimeoutNs) {
        return Fail(
            fmt::format("the peer did not answer within {} s", kSyncTimeoutNs / 1'000'000'000));
      }
      if (now - last_probe_ns_ >= probe_interval_ns_) {
        Probe();
        SentProbe();
        probe_interval_ns_ = std::min<int64_t>(2 * probe_interval_ns_, 1'000'000'000);
      }
      return;
    }
    if (now - last_progress_ns_ > kIterationTimeoutNs) Fail("timed out");
  }

  std::string error_;
  int64_t sync_start_ns_ = 0;
  int64_t last_probe_ns_ = 0;
  int64_t probe_interval_ns_ = kProbeIntervalNs;
  int64_t last_progress_ns_ = 0;
};

template <typename T>
class PingComponent final : public ActiveComponent {
 public:
  PingComponent(benchmark::State* state, const Peer* peer, const PayloadCase& c, const Plan& plan,
                const std::string& prefix)
      : ActiveComponent(state, peer), ping_msg_(c), warmup_left_(plan.latency_warmup) {
    ping_ = &DeclareOutput<T>("ping", LatencyQos());
    ping_->set_topic(PingTopic(prefix));
    DeclareInput<T>("pong", LatencyQos(), [this](const T& msg, const SampleInfo&) {
      OnPong(msg);
    }).set_topic(PongTopic(prefix));
    rtts_.reserve(static_cast<size_t>(state->max_iterations));
  }

  std::vector<double>& rtts() { return rtts_; }

 private:
  void Probe() override { SendPing(); }

  void SendPing() {
    ping_msg_.msg().header.stamp_ns = 0;  // Publish stamps it with the framework clock
    sent_ns_ = MonoNs();
    ping_->Publish(ping_msg_.msg());
    expected_ = ping_msg_.msg().header.seq;
  }

  void OnPong(const T& msg) {
    // While syncing, the answer to any probe will do.
    if (done_ || (synced_ && msg.header.seq != expected_)) return;
    const int64_t now = MonoNs();
    Progress();
    if (measuring_) {
      const double dt = (now - sent_ns_) * 1e-9;
      state_->SetIterationTime(dt);
      rtts_.push_back(dt);
    } else if (!synced_) {
      synced_ = true;
    } else if (warmup_left_ > 0) {
      --warmup_left_;
    }
    if (!measuring_ && synced_ && warmup_left_ == 0) measuring_ = true;
    if (measuring_ && !state_->KeepRunning()) {
      done_ = true;
      RequestShutdown(0, "done");
      return;
    }
    SendPing();
  }

  Output<T>* ping_;
  OwnedMessage<T> ping_msg_;
  int warmup_left_;
  bool measuring_ = false;
  uint32_t expected_ = 0;
  int64_t sent_ns_ = 0;
  std::vector<double> rtts_;
};

template <typename T>
class StreamComponent final : public ActiveComponent {
 public:
  StreamComponent(benchmark::State* state, const Peer* peer, const PayloadCase& c, const Plan& plan,
                  const std::string& prefix)
      : ActiveComponent(state, peer), sample_(c), batch_(plan.throughput_batch) {
    data_ = &DeclareOutput<T>("data", DataQos());
    data_->set_topic(DataTopic(prefix));
    DeclareInput<ssg_core_Blob>("ack", AckQos(),
                                [this](const ssg_core_Blob& ack, const SampleInfo&) { OnAck(ack); })
        .set_topic(AckTopic(prefix));
  }

  int64_t samples() const { return samples_; }
  double seconds() const { return (last_ns_ - start_ns_) * 1e-9; }

 private:
  enum class Phase { kSync, kWarmup, kMeasure, kDrain };

  void Probe() override { Send(1); }

  void Send(int n) {
    for (int i = 0; i < n; ++i) {
      sample_.msg().header.stamp_ns = 0;  // Publish stamps it with the framework clock
      SetMark(sample_.msg().header, i == n - 1);
      data_->Publish(sample_.msg());
    }
    pending_.push_back(sample_.msg().header.seq);
  }

  void OnAck(const ssg_core_Blob& ack) {
    if (done_ || pending_.empty()) return;
    if (phase_ == Phase::kSync) {
      // The answer to any probe will do.
      if (std::find(pending_.begin(), pending_.end(), ack.header.seq) == pending_.end()) return;
      pending_.clear();
    } else {
      if (ack.header.seq != pending_.front()) return;
      pending_.pop_front();
    }
    const int64_t now = MonoNs();
    const int64_t count = ack.header.stamp_ns;
    Progress();
    switch (phase_) {
      case Phase::kSync:
        synced_ = true;
        phase_ = Phase::kWarmup;
        Send(batch_);
        Send(batch_);
        return;
      case Phase::kWarmup:
        phase_ = Phase::kMeasure;
        start_ns_ = last_ns_ = now;
        last_count_ = count;
        if (state_->KeepRunning()) {
          Send(batch_);
        } else {
          phase_ = Phase::kDrain;
        }
        return;
      case Phase::kMeasure:
        if (count - last_count_ != batch_) {
          return Fail(fmt::format("the sink received {} samples of a batch of {}",
                                  count - last_count_, batch_));
        }
        state_->SetIterationTime((now - last_ns_) * 1e-9);
        samples_ += batch_;
        last_ns_ = now;
        last_count_ = count;
        if (state_->KeepRunning()) {
          Send(batch_);
          return;
        }
        phase_ = Phase::kDrain;
        break;
      case Phase::kDrain:
        break;
    }
    // Drain: the last batch in flight, so that the writer is deleted with nothing
    // unacknowledged.
    if (pending_.empty()) {
      done_ = true;
      RequestShutdown(0, "done");
    }
  }

  Output<T>* data_;
  OwnedMessage<T> sample_;
  const int batch_;
  Phase phase_ = Phase::kSync;
  std::deque<uint32_t> pending_;
  int64_t last_count_ = 0;
  int64_t start_ns_ = 0;
  int64_t last_ns_ = 0;
  int64_t samples_ = 0;
};

// Runs `component` in an Executor on this thread; reports its failure to `state`.
template <typename C>
C* RunActive(benchmark::State& state, std::unique_ptr<C> component,
             std::unique_ptr<Executor>* executor) {
  Executor::Options o;
  o.process_name = "bench_active";
  o.domain_id = g_domain_id;
  *executor = std::make_unique<Executor>(o);
  C* raw = component.get();
  (*executor)->Add(std::move(component), "active", "bench.active");
  const int code = (*executor)->Run();
  if (!raw->error().empty()) {
    state.SkipWithError(raw->error().c_str());
  } else if (code != 0) {
    std::string why = fmt::format("executor exited with code {}", code);
    for (const auto& s : (*executor)->stats()) {
      if (s.failed) why += ": " + s.failure;
    }
    state.SkipWithError(why.c_str());
  }
  return raw;
}

template <typename T>
void FrameworkLatency(benchmark::State& state, const PayloadCase& c, const Plan& plan,
                      const Peer& peer, const std::string& prefix) {
  std::unique_ptr<Executor> executor;
  auto* ping = RunActive(state, std::make_unique<PingComponent<T>>(&state, &peer, c, plan, prefix),
                         &executor);
  if (!state.error_occurred()) ReportLatency(state, std::move(ping->rtts()));
}

template <typename T>
void FrameworkThroughput(benchmark::State& state, const PayloadCase& c, const Plan& plan,
                         const Peer& peer, const std::string& prefix) {
  std::unique_ptr<Executor> executor;
  auto* stream = RunActive(
      state, std::make_unique<StreamComponent<T>>(&state, &peer, c, plan, prefix), &executor);
  if (!state.error_occurred()) ReportThroughput(state, c, stream->samples(), stream->seconds());
}

// =======================================================================================

enum class Measure { kLatency, kThroughput };

template <typename T>
void RunCase(benchmark::State& state, Measure measure, Impl impl, bool cross_process,
             const PayloadCase& c) {
  const Plan plan = PlanFor(c, cross_process);
  const std::string prefix =
      NextPrefix(measure == Measure::kLatency ? "lat" : "thr", impl, cross_process, c);
  try {
    PeerConfig pc;
    pc.role = measure == Measure::kLatency ? Role::kPonger : Role::kSink;
    pc.impl = impl;
    pc.kind = c.kind;
    pc.domain_id = g_domain_id;
    pc.prefix = prefix;
    auto peer = StartPeer(pc, cross_process);
    if (measure == Measure::kLatency) {
      if (impl == Impl::kRaw) {
        RawLatency<T>(state, c, plan, *peer, prefix);
      } else {
        FrameworkLatency<T>(state, c, plan, *peer, prefix);
      }
    } else {
      if (impl == Impl::kRaw) {
        RawThroughput<T>(state, c, plan, *peer, prefix);
      } else {
        FrameworkThroughput<T>(state, c, plan, *peer, prefix);
      }
    }
  } catch (const std::exception& e) {
    if (!state.error_occurred()) state.SkipWithError(e.what());
  }
}

void RegisterAll() {
  for (const Measure measure : {Measure::kLatency, Measure::kThroughput}) {
    for (const bool cross_process : {false, true}) {
      for (const PayloadCase& c : PayloadCases()) {
        for (const Impl impl : {Impl::kRaw, Impl::kFramework}) {
          const Plan plan = PlanFor(c, cross_process);
          const std::string name =
              fmt::format("BM_{}/{}/{}/{}", measure == Measure::kLatency ? "Latency" : "Throughput",
                          ImplName(impl), cross_process ? "cross_process" : "same_process", c.name);
          auto fn = [measure, impl, cross_process, &c](benchmark::State& state) {
            if (c.kind == MessageKind::kBlob) {
              RunCase<ssg_core_Blob>(state, measure, impl, cross_process, c);
            } else {
              RunCase<ssg_msgs_PointCloud>(state, measure, impl, cross_process, c);
            }
          };
          benchmark::RegisterBenchmark(name.c_str(), fn)
              ->UseManualTime()
              ->Unit(measure == Measure::kLatency ? benchmark::kMicrosecond
                                                  : benchmark::kMillisecond)
              ->Iterations(measure == Measure::kLatency ? plan.latency_iterations
                                                        : plan.throughput_iterations);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ssg::bench

int main(int argc, char** argv) {
  if (int code = ssg::bench::MaybeRunPeerProcess(argc, argv); code >= 0) return code;

  ssg::set_log_threshold(ssg::LogLevel::kWarn);
  // A domain of its own per run, apart from the tests' and other benchmarks'.
  ssg::bench::g_domain_id = 100 + static_cast<uint32_t>(getpid() % 100);
  benchmark::AddCustomContext("dds_domain", std::to_string(ssg::bench::g_domain_id));
  benchmark::AddCustomContext("cyclone_config", "ssg::dds::MakeCycloneConfig (loopback only)");
  ssg::bench::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // Keeps the domain (and Cyclone's threads) open for the whole run, so that a
  // benchmark does not pay for creating it.
  ssg::dds::Participant keep_domain(ssg::bench::g_domain_id);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
