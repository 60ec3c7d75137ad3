#include "bench_peers.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "ssg/framework/clock.h"
#include "ssg/framework/component.h"
#include "ssg/framework/executor.h"
#include "ssg/framework/log.h"

namespace ssg::bench {
namespace {

constexpr const char* kPeerFlag = "--ssg_bench_peer";
// A child never outlives this, whatever happens to its parent.
constexpr int kChildMaxSeconds = 900;

// This binary's path, for re-executing it. readlink (unlike exec of /proc/self/exe)
// also gives the right answer under valgrind.
std::string SelfPath() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "/proc/self/exe";
  return std::string(buf, static_cast<size_t>(n));
}

// The body of a peer: Run() blocks until Stop() is called from another thread.
class PeerBody {
 public:
  virtual ~PeerBody() = default;
  virtual void Run() = 0;
  virtual void Stop() = 0;
};

// ---------------------------------------------------------------------------------------
// Raw Cyclone: a waitset with a read condition and a guard, loaned takes, dds_write.

template <typename T>
class RawPeer final : public PeerBody {
 public:
  explicit RawPeer(const PeerConfig& c) : role_(c.role), participant_(c.domain_id) {
    const bool ponger = role_ == Role::kPonger;
    const dds_entity_t p = participant_.get();
    in_topic_ = MakeTopic(dds::MessageTraits<T>::descriptor(),
                          ponger ? PingTopic(c.prefix) : DataTopic(c.prefix));
    out_topic_ = ponger ? MakeTopic(dds::MessageTraits<T>::descriptor(), PongTopic(c.prefix))
                        : MakeTopic(&ssg_core_Blob_desc, AckTopic(c.prefix));
    dds::QosHandle in_qos(ponger ? LatencyQos() : DataQos());
    dds::QosHandle out_qos(ponger ? LatencyQos() : AckQos());
    reader_ = dds::Entity(dds::Check(dds_create_reader(p, in_topic_.get(), in_qos.get(), nullptr),
                                     "dds_create_reader"));
    writer_ = dds::Entity(dds::Check(dds_create_writer(p, out_topic_.get(), out_qos.get(), nullptr),
                                     "dds_create_writer"));
    waitset_ = dds::Entity(dds::Check(dds_create_waitset(p), "dds_create_waitset"));
    condition_ = dds::Entity(dds::Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                                        "dds_create_readcondition"));
    guard_ = dds::Entity(dds::Check(dds_create_guardcondition(p), "dds_create_guardcondition"));
    dds::Check(dds_waitset_attach(waitset_.get(), condition_.get(), 0), "dds_waitset_attach");
    dds::Check(dds_waitset_attach(waitset_.get(), guard_.get(), 1), "dds_waitset_attach");
  }

  void Run() override {
    void* samples[kTakeBatch];
    dds_sample_info_t infos[kTakeBatch];
    dds_attach_t triggered[2];
    while (!stop_.load()) {
      dds::Check(dds_waitset_wait(waitset_.get(), triggered, 2, DDS_MSECS(50)), "dds_waitset_wait");
      for (;;) {
        samples[0] = nullptr;
        const dds_return_t n = dds_take(reader_.get(), samples, infos, kTakeBatch, kTakeBatch);
        if (n <= 0) break;
        for (dds_return_t i = 0; i < n; ++i) {
          if (infos[i].valid_data) OnSample(*static_cast<const T*>(samples[i]));
        }
        dds_return_loan(reader_.get(), samples, n);
        if (n < kTakeBatch) break;
      }
    }
  }

  void Stop() override {
    stop_.store(true);
    dds_set_guardcondition(guard_.get(), true);
  }

 private:
  dds::Entity MakeTopic(const dds_topic_descriptor_t* desc, const std::string& name) {
    return dds::Entity(
        dds::Check(dds_create_topic(participant_.get(), desc, name.c_str(), nullptr, nullptr),
                   "dds_create_topic " + name));
  }

  void OnSample(const T& msg) {
    if (role_ == Role::kPonger) {
      dds::Check(dds_write(writer_.get(), &msg), "dds_write");
      return;
    }
    ++received_;
    if (IsMarked(msg.header)) {
      ssg_core_Blob ack{};
      ack.header.seq = msg.header.seq;
      ack.header.stamp_ns = static_cast<int64_t>(received_);
      SetMark(ack.header, false);
      dds::Check(dds_write(writer_.get(), &ack), "dds_write");
    }
  }

  const Role role_;
  // Declared first: deleted last, after the entities it owns.
  dds::Participant participant_;
  dds::Entity in_topic_;
  dds::Entity out_topic_;
  dds::Entity reader_;
  dds::Entity writer_;
  dds::Entity waitset_;
  dds::Entity condition_;
  dds::Entity guard_;
  std::atomic<bool> stop_{false};
  uint64_t received_ = 0;
};

// ---------------------------------------------------------------------------------------
// Framework: a Component whose input callback writes on its output, run by an Executor.

template <typename T>
class PongComponent final : public Component {
 public:
  explicit PongComponent(const std::string& prefix) {
    pong_ = &DeclareOutput<T>("pong", LatencyQos());
    pong_->set_topic(PongTopic(prefix));
    DeclareInput<T>("ping", LatencyQos(), [this](const T& msg, const SampleInfo&) {
      pong_->Write(msg);
    }).set_topic(PingTopic(prefix));
  }

 private:
  Output<T>* pong_;
};

template <typename T>
class SinkComponent final : public Component {
 public:
  explicit SinkComponent(const std::string& prefix) {
    ack_ = &DeclareOutput<ssg_core_Blob>("ack", AckQos());
    ack_->set_topic(AckTopic(prefix));
    DeclareInput<T>("data", DataQos(), [this](const T& msg, const SampleInfo&) {
      ++received_;
      if (IsMarked(msg.header)) {
        ssg_core_Blob ack{};
        ack.header.seq = msg.header.seq;
        ack.header.stamp_ns = static_cast<int64_t>(received_);
        SetMark(ack.header, false);
        ack_->Write(ack);
      }
    }).set_topic(DataTopic(prefix));
  }

 private:
  Output<ssg_core_Blob>* ack_;
  uint64_t received_ = 0;
};

template <typename T>
class FrameworkPeer final : public PeerBody {
 public:
  explicit FrameworkPeer(const PeerConfig& c) : executor_(MakeOptions(c)) {
    if (c.role == Role::kPonger) {
      executor_.Add(std::make_unique<PongComponent<T>>(c.prefix), "ponger", "bench.ponger");
    } else {
      executor_.Add(std::make_unique<SinkComponent<T>>(c.prefix), "sink", "bench.sink");
    }
  }

  void Run() override {
    const int code = executor_.Run();
    if (code != 0) {
      std::string why = fmt::format("executor exited with code {}", code);
      for (const auto& s : executor_.stats()) {
        if (s.failed) why += ": " + s.name + " " + s.failure;
      }
      throw std::runtime_error(why);
    }
  }
  void Stop() override { executor_.Stop(0, "benchmark done"); }

 private:
  static Executor::Options MakeOptions(const PeerConfig& c) {
    Executor::Options o;
    o.process_name = c.role == Role::kPonger ? "bench_ponger" : "bench_sink";
    o.domain_id = c.domain_id;
    return o;
  }

  Executor executor_;
};

template <typename T>
std::unique_ptr<PeerBody> MakeBodyOf(const PeerConfig& c) {
  if (c.impl == Impl::kRaw) return std::make_unique<RawPeer<T>>(c);
  return std::make_unique<FrameworkPeer<T>>(c);
}

std::unique_ptr<PeerBody> MakeBody(const PeerConfig& c) {
  if (c.kind == MessageKind::kBlob) return MakeBodyOf<ssg_core_Blob>(c);
  return MakeBodyOf<ssg_msgs_PointCloud>(c);
}

// ---------------------------------------------------------------------------------------
// Same process: the body on a thread.

class PeerThread final : public Peer {
 public:
  explicit PeerThread(const PeerConfig& c) : body_(MakeBody(c)) {
    thread_ = std::thread([this] {
      try {
        body_->Run();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu_);
        error_ = std::string("peer failed: ") + e.what();
      }
      done_.store(true);
    });
  }
  ~PeerThread() override {
    body_->Stop();
    thread_.join();
  }
  bool alive() const override { return !done_.load(); }
  std::string error() const override {
    std::lock_guard<std::mutex> lock(mu_);
    if (error_.empty() && done_.load()) return "peer thread stopped";
    return error_;
  }

 private:
  std::unique_ptr<PeerBody> body_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  mutable std::mutex mu_;
  std::string error_;
};

// ---------------------------------------------------------------------------------------
// Cross process: this binary re-executed with --ssg_bench_peer.

class PeerProcess final : public Peer {
 public:
  explicit PeerProcess(const PeerConfig& c) {
    // Everything the child needs is built before fork: only async-signal-safe calls
    // between fork and exec (the parent has Cyclone's threads running).
    std::vector<std::string> args = {
        "ssg_pubsub_bench",
        kPeerFlag,
        c.role == Role::kPonger ? "ponger" : "sink",
        ImplName(c.impl),
        MessageKindName(c.kind),
        std::to_string(c.domain_id),
        c.prefix,
    };
    const std::string path = SelfPath();
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(1);
      // Cyclone opens its sockets without FD_CLOEXEC: without this the child would hold
      // the parent's sockets for as long as it lives.
      if (close_range(3, ~0U, 0) != 0) {
        for (int fd = 3; fd < 1024; ++fd) close(fd);
      }
      execv(path.c_str(), argv.data());
      _exit(127);
    }
  }

  ~PeerProcess() override {
    if (!Reap(false)) {
      kill(pid_, SIGTERM);
      for (int i = 0; i < 300 && !Reap(false); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!exited_) {
        kill(pid_, SIGKILL);
        Reap(true);
      }
    }
  }

  bool alive() const override { return !const_cast<PeerProcess*>(this)->Reap(false); }

  std::string error() const override {
    if (alive()) return "";
    if (WIFEXITED(status_))
      return fmt::format("peer process exited with code {}", WEXITSTATUS(status_));
    if (WIFSIGNALED(status_))
      return fmt::format("peer process killed by signal {}", WTERMSIG(status_));
    return "peer process stopped";
  }

 private:
  // Whether the child has exited (reaping it once).
  bool Reap(bool block) {
    if (exited_) return true;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, block ? 0 : WNOHANG);
    if (r == pid_ || (r < 0 && errno == ECHILD)) {
      exited_ = true;
      status_ = status;
    }
    return exited_;
  }

  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace

const char* ImplName(Impl impl) { return impl == Impl::kRaw ? "raw" : "framework"; }

std::unique_ptr<Peer> StartPeer(const PeerConfig& config, bool cross_process) {
  if (cross_process) return std::make_unique<PeerProcess>(config);
  return std::make_unique<PeerThread>(config);
}

int MaybeRunPeerProcess(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], kPeerFlag) != 0) return -1;
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s %s ponger|sink raw|framework blob|cloud DOMAIN PREFIX\n",
                 argv[0], kPeerFlag);
    return 2;
  }
  set_log_threshold(LogLevel::kWarn);
  PeerConfig c;
  try {
    const std::string role = argv[2];
    const std::string impl = argv[3];
    if (role != "ponger" && role != "sink") throw Error("unknown role '" + role + "'");
    if (impl != "raw" && impl != "framework") throw Error("unknown impl '" + impl + "'");
    c.role = role == "ponger" ? Role::kPonger : Role::kSink;
    c.impl = impl == "raw" ? Impl::kRaw : Impl::kFramework;
    c.kind = ParseMessageKind(argv[4]);
    c.domain_id = static_cast<uint32_t>(std::stoul(argv[5]));
    c.prefix = argv[6];
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ssg_pubsub_bench peer: %s\n", e.what());
    return 2;
  }

  // SIGTERM (from the parent) and SIGINT are taken synchronously on this thread:
  // blocked before any thread exists, so that Cyclone's threads inherit the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::unique_ptr<PeerBody> body;
  try {
    body = MakeBody(c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ssg_pubsub_bench peer: %s\n", e.what());
    return 1;
  }
  std::atomic<bool> done{false};
  std::string error;
  std::thread runner([&] {
    try {
      body->Run();
    } catch (const std::exception& e) {
      error = e.what();
    }
    done.store(true);
  });
  const int64_t give_up_ns = Clock::MonotonicNowNs() + kChildMaxSeconds * 1'000'000'000LL;
  while (!done.load() && Clock::MonotonicNowNs() < give_up_ns) {
    timespec slice{0, 100'000'000};
    if (sigtimedwait(&stop_signals, nullptr, &slice) > 0) break;
  }
  body->Stop();
  runner.join();
  if (!error.empty()) {
    std::fprintf(stderr, "ssg_pubsub_bench peer (%s %s): %s\n", argv[2], argv[3], error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace ssg::bench
