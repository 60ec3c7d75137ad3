#include "ssg/framework/clock.h"

#include <time.h>

namespace ssg {
namespace {
int64_t Read(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

int64_t Clock::WallNowNs() { return Read(CLOCK_REALTIME); }
int64_t Clock::MonotonicNowNs() { return Read(CLOCK_MONOTONIC); }

int64_t Clock::NowNs() const {
  return source_ == Source::kWall ? WallNowNs() : sim_ns_.load(std::memory_order_acquire);
}

bool Clock::AdvanceSim(int64_t sim_time_ns) {
  int64_t cur = sim_ns_.load(std::memory_order_relaxed);
  if (sim_time_ns <= cur) return false;
  sim_ns_.store(sim_time_ns, std::memory_order_release);
  return true;
}

}  // namespace ssg
