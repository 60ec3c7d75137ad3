#pragma once

#include <map>
#include <string>
#include <vector>

namespace ssg {

enum class RestartPolicy { kNever, kOnFailure, kAlways };
/// "never", "on-failure", "always".
const char* RestartPolicyName(RestartPolicy p);

/// One supervised child process.
struct ChildSpec {
  std::string name;                          ///< prefix of its output lines: "[name] ..."
  std::vector<std::string> argv;             ///< argv[0] is the executable path
  std::map<std::string, std::string> env;    ///< added to (or replacing in) the parent's env
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 3;                      ///< for kOnFailure / kAlways
  double restart_delay_s = 0.5;              ///< pause before a restart
  /// When this child ends for good with 0, the others are stopped (SIGTERM) and the
  /// run ends with 0 if they stop cleanly: the final consumer of a demo or a test.
  bool ends_run = false;
};

struct SupervisorOptions {
  /// [s] after SIGTERM, how long children get to exit before SIGKILL.
  double stop_grace_s = 5.0;
  /// Where the prefixed lines go (file descriptors; normally 1 and 2).
  int out_fd = 1;
  int err_fd = 2;
};

/// Result of one supervised run.
struct SupervisorResult {
  /// 0 if every child ended with 0; otherwise the exit code of the first child that
  /// failed for good (128 + signal number if it was killed by a signal), or 130/143
  /// when the supervisor itself was interrupted by SIGINT/SIGTERM.
  int exit_code = 0;
  /// Per child: its last exit code (same encoding) and how often it was restarted.
  std::map<std::string, int> exit_codes;
  std::map<std::string, int> restarts;
  std::string reason;  ///< one line: why the run ended
};

/// Starts every child (fork/exec, stdout and stderr through pipes, each line
/// prefixed by the child's name, children die with the supervisor via
/// PR_SET_PDEATHSIG), restarts them per policy, and returns when all have ended.
/// When a child fails for good (non-zero and no restart left) the others are
/// stopped (SIGTERM, then SIGKILL after the grace period). SIGINT/SIGTERM to the
/// supervisor stops all children the same way. Never throws for a child's failure;
/// throws ssg::Error only if it cannot start at all (e.g. an empty argv).
SupervisorResult Supervise(const std::vector<ChildSpec>& children,
                           const SupervisorOptions& options = {});

}  // namespace ssg
