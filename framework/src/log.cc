#include "ssg/framework/log.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace ssg {
namespace {

LogLevel ThresholdFromEnv() {
  const char* v = std::getenv("SSG_LOG_LEVEL");
  if (v == nullptr) return LogLevel::kInfo;
  if (std::strcmp(v, "debug") == 0) return LogLevel::kDebug;
  if (std::strcmp(v, "warn") == 0) return LogLevel::kWarn;
  if (std::strcmp(v, "error") == 0) return LogLevel::kError;
  return LogLevel::kInfo;
}

std::atomic<int>& Threshold() {
  static std::atomic<int> t{static_cast<int>(ThresholdFromEnv())};
  return t;
}

const char* LevelTag(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
  }
  return "?";
}

}  // namespace

LogLevel log_threshold() { return static_cast<LogLevel>(Threshold().load()); }
void set_log_threshold(LogLevel level) { Threshold().store(static_cast<int>(level)); }

void Log(LogLevel level, std::string_view who, std::string_view message) {
  if (level < log_threshold()) return;
  std::string line = fmt::format("{} [{}] {}\n", LevelTag(level), who, message);
  // One write() per line keeps lines whole when several threads or processes share stderr.
  static std::mutex mu;
  std::lock_guard<std::mutex> lock(mu);
  size_t off = 0;
  while (off < line.size()) {
    ssize_t n = ::write(2, line.data() + off, line.size() - off);
    if (n <= 0) break;
    off += static_cast<size_t>(n);
  }
}

}  // namespace ssg
