#include "ssg/experiment/trial_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ssg/experiment/placement_sampler.h"

namespace ssg::experiment {

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string Tail(const std::string& text, size_t bytes) {
  if (text.size() <= bytes) return text;
  size_t from = text.size() - bytes;
  const size_t nl = text.find('\n', from);
  if (nl != std::string::npos && nl + 1 < text.size()) from = nl + 1;
  return text.substr(from);
}

}  // namespace

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw ExperimentError("cannot read /proc/self/exe: " + ec.message());
  return exe.parent_path().string();
}

TrialRunner::TrialRunner(int max_parallel) : max_parallel_(max_parallel) {
  if (max_parallel < 1) throw ExperimentError("trial runner: max_parallel must be >= 1");
}

TrialRunner::~TrialRunner() { KillAll(); }

pid_t TrialRunner::Spawn(const ChildSpec& spec) {
  if (spec.argv.empty()) throw ExperimentError("trial runner: empty argv");
  // Opened before the fork: an error is reported here, not lost in the child.
  const int out = open(spec.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw ExperimentError(spec.stdout_path + ": " + std::strerror(errno));
  const int err = open(spec.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (err < 0) {
    close(out);
    throw ExperimentError(spec.stderr_path + ": " + std::strerror(errno));
  }
  std::vector<char*> argv;
  for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(out);
    close(err);
    throw ExperimentError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, 0);
    // A trial must not outlive its experiment (killed with -9, it cannot kill its
    // children): a trial left running would hold its DDS domain, and `--resume` would
    // then record a collision with it as a failure. The exec keeps the setting.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(argv[0], argv.data());
    const std::string msg = std::string("exec ") + argv[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(STDERR_FILENO, msg.data(), msg.size());
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent: no race with a kill right after
  close(out);
  close(err);
  return pid;
}

void TrialRunner::KillAll() {
  for (const Running& r : running_) {
    kill(-r.pid, SIGKILL);
    kill(r.pid, SIGKILL);
    int status = 0;
    waitpid(r.pid, &status, 0);
  }
  running_.clear();
}

bool TrialRunner::Run(size_t count, const std::function<ChildSpec(size_t, int)>& make,
                      const std::function<void(size_t, const ChildResult&)>& done,
                      const std::function<bool()>& stop) {
  size_t next = 0;
  std::vector<bool> slot_busy(max_parallel_, false);
  while (next < count || !running_.empty()) {
    if (stop && stop()) {
      KillAll();
      return false;
    }
    while (next < count && static_cast<int>(running_.size()) < max_parallel_) {
      const int slot = static_cast<int>(std::find(slot_busy.begin(), slot_busy.end(), false) -
                                        slot_busy.begin());
      ChildSpec spec = make(next, slot);
      const pid_t pid = Spawn(spec);
      slot_busy[slot] = true;
      running_.push_back({next, slot, pid, std::move(spec), std::chrono::steady_clock::now()});
      ++next;
    }
    bool any = false;
    for (size_t i = 0; i < running_.size();) {
      Running& r = running_[i];
      ChildResult res;
      int status = 0;
      const pid_t w = waitpid(r.pid, &status, WNOHANG);
      const auto now = std::chrono::steady_clock::now();
      res.wall_s = std::chrono::duration<double>(now - r.started).count();
      if (w == 0 && res.wall_s <= r.spec.wall_timeout_s) {
        ++i;
        continue;
      }
      if (w == 0) {  // over its wall-clock limit
        kill(-r.pid, SIGKILL);
        kill(r.pid, SIGKILL);
        waitpid(r.pid, &status, 0);
        res.timed_out = true;
      } else if (WIFEXITED(status)) {
        res.exit_code = WEXITSTATUS(status);
      } else if (WIFSIGNALED(status)) {
        res.signaled = true;
        res.signal = WTERMSIG(status);
      }
      res.stdout_text = ReadFile(r.spec.stdout_path);
      res.stderr_tail = Tail(ReadFile(r.spec.stderr_path), 2048);
      const size_t index = r.index;
      slot_busy[r.slot] = false;
      running_.erase(running_.begin() + i);
      done(index, res);
      any = true;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace ssg::experiment
