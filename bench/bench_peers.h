#pragma once

// The passive end of each benchmark: a ponger (echoes every ping on the pong topic)
// or a sink (counts samples, acknowledges marked ones), written once against the raw
// Cyclone C API and once as a framework Component run by an ssg::Executor. It runs on
// a thread of the benchmark process (same_process) or in a child process, which is
// this binary re-executed with --ssg_bench_peer (cross_process).

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench_payload.h"

namespace ssg::bench {

enum class Impl { kRaw, kFramework };
enum class Role { kPonger, kSink };

const char* ImplName(Impl impl);  ///< "raw", "framework"

/// Cyclone's take batch, the same as the executor's (executor.cc kTakeBatch), so that
/// the raw loops take exactly as the framework does.
constexpr int kTakeBatch = 16;

struct PeerConfig {
  Role role = Role::kPonger;
  Impl impl = Impl::kRaw;
  MessageKind kind = MessageKind::kBlob;
  uint32_t domain_id = 0;
  std::string prefix;  ///< topic prefix, unique per run
};

/// A running ponger or sink.
class Peer {
 public:
  virtual ~Peer() = default;
  /// False once the peer stopped (crashed, failed or exited).
  virtual bool alive() const = 0;
  /// Why the peer stopped, or "" while it runs.
  virtual std::string error() const = 0;
};

/// Starts the peer on a thread of this process, or in a child process. The child
/// creates its participant through ssg::dds::Participant too, and is killed when this
/// thread exits (PR_SET_PDEATHSIG) or the Peer is destroyed.
std::unique_ptr<Peer> StartPeer(const PeerConfig& config, bool cross_process);

/// The child's entry point: when argv[1] is "--ssg_bench_peer", runs the peer until
/// SIGTERM and returns the process exit code; otherwise returns -1.
int MaybeRunPeerProcess(int argc, char** argv);

}  // namespace ssg::bench
