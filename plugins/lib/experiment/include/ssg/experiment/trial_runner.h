#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ssg::experiment {

/// One child process to run: argv (argv[0] the executable's path), where its stdout and
/// stderr go, and its wall-clock limit.
struct ChildSpec {
  std::vector<std::string> argv;
  std::string stdout_path, stderr_path;
  double wall_timeout_s = 120.0;
};

/// How a child ended.
struct ChildResult {
  bool timed_out = false;
  bool signaled = false;
  int exit_code = -1;    ///< when it exited
  int signal = 0;        ///< when it was killed by a signal (not ours)
  double wall_s = 0.0;
  std::string stdout_text;
  std::string stderr_tail;  ///< the last lines of its stderr (up to ~2 KB)
};

/// Runs children, at most `max_parallel` at a time, each in its own process group so
/// that a timeout (SIGKILL) takes whatever it started with it. Slots are numbered 0 ..
/// max_parallel-1; a job knows its slot before it starts (for a per-slot DDS domain).
class TrialRunner {
 public:
  explicit TrialRunner(int max_parallel);
  ~TrialRunner();  ///< kills any child still running
  TrialRunner(const TrialRunner&) = delete;
  TrialRunner& operator=(const TrialRunner&) = delete;

  /// Runs `count` jobs; `make(i, slot)` builds job i's spec when a slot frees up, `done(i,
  /// result)` is called in the caller's thread as each one ends (in completion order).
  /// `stop()` is polled: when true, running children are killed and Run returns false.
  bool Run(size_t count, const std::function<ChildSpec(size_t index, int slot)>& make,
           const std::function<void(size_t index, const ChildResult&)>& done,
           const std::function<bool()>& stop);

 private:
  struct Running {
    size_t index;
    int slot;
    pid_t pid;
    ChildSpec spec;
    std::chrono::steady_clock::time_point started;
  };
  pid_t Spawn(const ChildSpec& spec);
  void KillAll();

  int max_parallel_;
  std::vector<Running> running_;
};

/// The directory of the running executable (/proc/self/exe), where `ssg-grasp` is.
std::string ExecutableDir();

}  // namespace ssg::experiment
