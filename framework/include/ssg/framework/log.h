#pragma once

#include <string_view>

#include <fmt/format.h>

namespace ssg {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// Writes one line to stderr: "<level> [<who>] <message>". Thread-safe.
void Log(LogLevel level, std::string_view who, std::string_view message);

/// Lines below this level are dropped. Set from SSG_LOG_LEVEL (debug|info|warn|error).
LogLevel log_threshold();
void set_log_threshold(LogLevel level);

template <typename... Args>
void LogInfo(std::string_view who, fmt::format_string<Args...> f, Args&&... args) {
  if (log_threshold() <= LogLevel::kInfo) Log(LogLevel::kInfo, who, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogWarn(std::string_view who, fmt::format_string<Args...> f, Args&&... args) {
  if (log_threshold() <= LogLevel::kWarn) Log(LogLevel::kWarn, who, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogError(std::string_view who, fmt::format_string<Args...> f, Args&&... args) {
  Log(LogLevel::kError, who, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogDebug(std::string_view who, fmt::format_string<Args...> f, Args&&... args) {
  if (log_threshold() <= LogLevel::kDebug) Log(LogLevel::kDebug, who, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace ssg
