#pragma once

#include <atomic>
#include <cstdint>

namespace ssg {

/// The only source of time for components. Either wall time (CLOCK_REALTIME, so
/// stamps compare across processes and hosts with synchronised clocks) or the
/// simulation clock carried on the bus (topic "clock", type ssg::core::Clock), so that
/// a simulator can drive every component and make a run independent of host speed.
class Clock {
 public:
  enum class Source { kWall, kSim };

  explicit Clock(Source source = Source::kWall) : source_(source) {}
  Source source() const { return source_; }

  /// [ns] now on this clock. Before the first simulation clock sample arrives the
  /// simulation clock reads 0.
  int64_t NowNs() const;

  /// Advances the simulation clock (called by the executor on each clock sample).
  /// Ignores samples that would move time backwards; returns whether time advanced.
  bool AdvanceSim(int64_t sim_time_ns);

  /// [ns] CLOCK_REALTIME, regardless of the source.
  static int64_t WallNowNs();
  /// [ns] CLOCK_MONOTONIC, for measuring durations inside a process.
  static int64_t MonotonicNowNs();

 private:
  Source source_;
  std::atomic<int64_t> sim_ns_{0};
};

}  // namespace ssg
