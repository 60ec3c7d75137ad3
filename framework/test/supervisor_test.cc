#include "ssg/framework/supervisor.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ssg/framework/error.h"

namespace ssg {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// An in-memory file to hand to the supervisor as out_fd/err_fd. Unlike a pipe it cannot
// fill up and block the supervisor while the test is not reading it.
class Capture {
 public:
  Capture() : fd_(memfd_create("supervisor_test", MFD_CLOEXEC)) { EXPECT_GE(fd_, 0); }
  ~Capture() { close(fd_); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  int fd() const { return fd_; }

  std::string Text() const {
    std::string text;
    char buf[65536];
    off_t offset = 0;
    ssize_t n;
    while ((n = pread(fd_, buf, sizeof(buf), offset)) > 0) {
      text.append(buf, static_cast<size_t>(n));
      offset += n;
    }
    return text;
  }

  std::vector<std::string> Lines() const {
    std::vector<std::string> lines;
    std::istringstream in(Text());
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
    return lines;
  }

 private:
  int fd_;
};

// A unique scratch directory, removed with its contents at the end of the test.
class TempDir {
 public:
  TempDir() {
    char templ[] = "/tmp/supervisor_test.XXXXXX";
    const char* dir = mkdtemp(templ);
    EXPECT_NE(dir, nullptr);
    path_ = dir != nullptr ? dir : "/tmp";
  }
  ~TempDir() {
    const std::string cmd = "rm -rf '" + path_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

ChildSpec Sh(const std::string& name, const std::string& script,
             RestartPolicy restart = RestartPolicy::kNever, int max_restarts = 3,
             double restart_delay_s = 0.05) {
  ChildSpec c;
  c.name = name;
  c.argv = {"/bin/sh", "-c", script};
  c.restart = restart;
  c.max_restarts = max_restarts;
  c.restart_delay_s = restart_delay_s;
  return c;
}

struct Captured {
  Capture out;
  Capture err;
  SupervisorOptions Options(double grace_s) const {
    SupervisorOptions o;
    o.stop_grace_s = grace_s;
    o.out_fd = out.fd();
    o.err_fd = err.fd();
    return o;
  }
};

// True if `pid` has ended: gone, or a zombie waiting for whoever adopted it.
bool ProcessEnded(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return true;
  const size_t paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] == 'Z';
}

TEST(RestartPolicyName, Names) {
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kNever), "never");
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kOnFailure), "on-failure");
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kAlways), "always");
}

TEST(Supervise, PrefixesLinesAndNeverInterleavesThem) {
  // Long lines (and stderr at the same time) so that reads end mid-line often.
  const std::string pad(300, 'x');
  auto printer = [&](const std::string& name) {
    return Sh(name, "i=0; while [ $i -lt 200 ]; do echo \"" + name + " $i " + pad +
                        "\"; echo \"err " + name + " $i\" >&2; i=$((i+1)); done");
  };
  Captured io;
  const SupervisorResult r = Supervise({printer("a"), printer("b")}, io.Options(2.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(r.exit_codes.at("a"), 0);
  EXPECT_EQ(r.exit_codes.at("b"), 0);

  std::map<std::string, int> next_out{{"a", 0}, {"b", 0}};
  for (const std::string& line : io.out.Lines()) {
    ASSERT_GE(line.size(), 4u) << line;
    const std::string name = line.substr(1, 1);
    ASSERT_TRUE(name == "a" || name == "b") << line;
    const std::string expected =
        "[" + name + "] " + name + " " + std::to_string(next_out[name]) + " " + pad;
    ASSERT_EQ(line, expected);
    ++next_out[name];
  }
  EXPECT_EQ(next_out["a"], 200);
  EXPECT_EQ(next_out["b"], 200);

  std::map<std::string, int> next_err{{"a", 0}, {"b", 0}};
  for (const std::string& line : io.err.Lines()) {
    ASSERT_GE(line.size(), 4u) << line;
    const std::string name = line.substr(1, 1);
    ASSERT_EQ(line, "[" + name + "] err " + name + " " + std::to_string(next_err[name]));
    ++next_err[name];
  }
  EXPECT_EQ(next_err["a"], 200);
  EXPECT_EQ(next_err["b"], 200);
}

TEST(Supervise, FlushesPartialLastLineAndCutsHugeLines) {
  Captured io;
  const SupervisorResult r =
      Supervise({Sh("tail", "printf 'first\\nno newline'"),
                 // 1.5 MB on one line: one 1 MiB piece, then the rest.
                 Sh("huge", "head -c 1500000 /dev/zero | tr '\\0' y; echo; echo after")},
                io.Options(2.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  std::vector<std::string> tail, huge;
  for (const std::string& line : io.out.Lines()) {
    if (line.rfind("[tail] ", 0) == 0) tail.push_back(line.substr(7));
    if (line.rfind("[huge] ", 0) == 0) huge.push_back(line.substr(7));
  }
  EXPECT_EQ(tail, (std::vector<std::string>{"first", "no newline"}));
  ASSERT_EQ(huge.size(), 3u);
  EXPECT_EQ(huge[0], std::string(1 << 20, 'y'));
  EXPECT_EQ(huge[1], std::string(1500000 - (1 << 20), 'y'));
  EXPECT_EQ(huge[2], "after");
}

TEST(Supervise, FailureStopsTheOthersWithSigterm) {
  // The grace is long so that finishing well before it shows SIGTERM did the job.
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise(
      {Sh("sensor", "sleep 0.2; echo bye; exit 3"), Sh("idle", "sleep 30")}, io.Options(3.0));
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.exit_codes.at("sensor"), 3);
  EXPECT_EQ(r.exit_codes.at("idle"), 128 + SIGTERM);
  EXPECT_EQ(r.restarts.at("sensor"), 0);
  EXPECT_EQ(r.restarts.at("idle"), 0);
  EXPECT_NE(r.reason.find("process 'sensor' exited with code 3"), std::string::npos) << r.reason;
  EXPECT_GE(elapsed, 0.2);
  EXPECT_LT(elapsed, 2.0);
  EXPECT_EQ(io.out.Text(), "[sensor] bye\n");
}

TEST(Supervise, SignalDeathIsEncodedAs128PlusSignal) {
  Captured io;
  const SupervisorResult r = Supervise({Sh("crash", "kill -SEGV $$")}, io.Options(1.0));
  EXPECT_EQ(r.exit_code, 128 + SIGSEGV);
  EXPECT_NE(r.reason.find("SIGSEGV"), std::string::npos) << r.reason;
}

TEST(Supervise, SuccessOfOneLeavesTheOthersRunning) {
  Captured io;
  const SupervisorResult r =
      Supervise({Sh("quick", "exit 0"), Sh("slow", "sleep 0.4; echo done")}, io.Options(1.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(r.exit_codes.at("slow"), 0);
  EXPECT_EQ(io.out.Text(), "[slow] done\n");
}

// Tests that the clean end of an ends_run child (a demo's final consumer) stops the
// others, and that the run then counts as a success.
TEST(Supervise, EndsRunChildStopsTheOthers) {
  Captured io;
  ChildSpec consumer = Sh("consumer", "sleep 0.2; echo got all");
  consumer.ends_run = true;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise(
      {consumer, Sh("producer", "trap 'echo stopping; exit 0' TERM; sleep 30 & wait")},
      io.Options(3.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(r.exit_codes.at("producer"), 0);
  EXPECT_NE(r.reason.find("process 'consumer' finished (ends_run)"), std::string::npos) << r.reason;
  EXPECT_LT(SecondsSince(start), 2.0);
  EXPECT_NE(io.out.Text().find("[producer] stopping"), std::string::npos) << io.out.Text();
}

TEST(Supervise, OnFailureRestartsExactlyMaxRestartsTimes) {
  TempDir dir;
  const std::string runs = dir.File("runs");
  const std::string ok_runs = dir.File("ok_runs");
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise(
      {Sh("flaky", "echo run >> '" + runs + "'; exit 1", RestartPolicy::kOnFailure, 2, 0.2),
       // Success is not a reason to restart under on-failure.
       Sh("fine", "echo run >> '" + ok_runs + "'", RestartPolicy::kOnFailure, 2, 0.0)},
      io.Options(1.0));
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(CountLines(runs), 3);
  EXPECT_EQ(CountLines(ok_runs), 1);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.restarts.at("flaky"), 2);
  EXPECT_EQ(r.restarts.at("fine"), 0);
  EXPECT_EQ(r.exit_codes.at("fine"), 0);
  EXPECT_EQ(r.reason,
            "process 'flaky' exited with code 1 (no restart left: policy on-failure, "
            "2 restarts used)");
  // Two restart delays of 0.2 s each.
  EXPECT_GE(elapsed, 0.4);
  EXPECT_LT(elapsed, 1.5);
}

TEST(Supervise, AlwaysRestartsAfterSuccessToo) {
  TempDir dir;
  const std::string runs = dir.File("runs");
  Captured io;
  const SupervisorResult r = Supervise(
      {Sh("loop", "echo run >> '" + runs + "'; echo hi", RestartPolicy::kAlways, 2, 0.02)},
      io.Options(1.0));
  EXPECT_EQ(CountLines(runs), 3);
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(r.restarts.at("loop"), 2);
  EXPECT_EQ(io.out.Text(), "[loop] hi\n[loop] hi\n[loop] hi\n");
}

TEST(Supervise, AlwaysDoesNotRestartWhileStopping) {
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise({Sh("server", "sleep 30", RestartPolicy::kAlways, 50, 0.0),
                                        Sh("broken", "sleep 0.2; exit 4")},
                                       io.Options(2.0));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(r.restarts.at("server"), 0);
  EXPECT_EQ(r.exit_codes.at("server"), 128 + SIGTERM);
  EXPECT_LT(SecondsSince(start), 1.5);
}

TEST(Supervise, ChildIgnoringSigtermIsKilledAfterGrace) {
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r =
      Supervise({Sh("stubborn", "trap '' TERM; sleep 30"), Sh("broken", "sleep 0.1; exit 5")},
                io.Options(0.5));
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_EQ(r.exit_codes.at("stubborn"), 128 + SIGKILL);
  EXPECT_GE(elapsed, 0.1 + 0.5);
  EXPECT_LT(elapsed, 5.0);
}

TEST(Supervise, StoppedChildIsContinuedSoItCanTerminate) {
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r =
      Supervise({Sh("frozen", "kill -STOP $$; sleep 30"), Sh("broken", "sleep 0.2; exit 6")},
                io.Options(3.0));
  EXPECT_EQ(r.exit_code, 6);
  EXPECT_EQ(r.exit_codes.at("frozen"), 128 + SIGTERM);
  EXPECT_LT(SecondsSince(start), 2.0);
}

void ExpectInterruptedBy(int sig) {
  struct sigaction before {};
  ASSERT_EQ(sigaction(sig, nullptr, &before), 0);

  Captured io;
  // Supervise installs the handlers; the thread only delivers the signal meanwhile.
  std::thread sender([sig] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(getpid(), sig);
  });
  const auto start = Clock::now();
  const SupervisorResult r =
      Supervise({Sh("idle", "sleep 30"),
                 // Exits cleanly on SIGTERM: that is a fine end, not a failure.
                 Sh("polite", "trap 'echo stopping; exit 0' TERM; sleep 30 & wait")},
                io.Options(3.0));
  const double elapsed = SecondsSince(start);
  sender.join();

  EXPECT_EQ(r.exit_code, 128 + sig);
  EXPECT_EQ(r.reason, std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM"));
  EXPECT_EQ(r.exit_codes.at("idle"), 128 + SIGTERM);
  EXPECT_EQ(r.exit_codes.at("polite"), 0);
  EXPECT_EQ(io.out.Text(), "[polite] stopping\n");
  EXPECT_GE(elapsed, 0.3);
  EXPECT_LT(elapsed, 2.0);

  struct sigaction after {};
  ASSERT_EQ(sigaction(sig, nullptr, &after), 0);
  EXPECT_EQ(after.sa_handler, before.sa_handler) << "the previous handler is restored";
}

TEST(Supervise, SigtermToSupervisorStopsChildrenAndReturns143) { ExpectInterruptedBy(SIGTERM); }

TEST(Supervise, SigintToSupervisorStopsChildrenAndReturns130) { ExpectInterruptedBy(SIGINT); }

TEST(Supervise, GrandchildrenAreStoppedWithTheirParent) {
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise(
      {// Leaves a background grandchild behind and exits right away.
       Sh("leaver", "sleep 30 & echo $!"),
       // Its grandchild survives SIGTERM; only SIGKILL to the group ends it.
       Sh("parent", "(trap '' TERM; sleep 30) & echo $!; wait"), Sh("broken", "sleep 0.3; exit 7")},
      io.Options(0.5));
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_LT(elapsed, 3.0);
  int grandchildren = 0;
  for (const std::string& line : io.out.Lines()) {
    const size_t space = line.find(' ');
    ASSERT_NE(space, std::string::npos) << line;
    const pid_t pid = std::stoi(line.substr(space + 1));
    EXPECT_TRUE(ProcessEnded(pid)) << line;
    ++grandchildren;
  }
  EXPECT_EQ(grandchildren, 2);
}

TEST(Supervise, GrandchildGetsItsGraceAndItsOutputIsKept) {
  // The outer shell dies on SIGTERM at once; the subshell cleans up for 0.3 s and
  // prints afterwards, through the pipe it inherited.
  Captured io;
  const auto start = Clock::now();
  const SupervisorResult r = Supervise(
      {Sh("parent", "(trap 'sleep 0.3; echo cleaned up; exit 0' TERM; sleep 30 & wait) & wait"),
       Sh("broken", "sleep 0.2; exit 8")},
      io.Options(3.0));
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_EQ(io.out.Text(), "[parent] cleaned up\n");
  EXPECT_GE(elapsed, 0.2 + 0.3);
  EXPECT_LT(elapsed, 2.0);
}

TEST(Supervise, EnvironmentIsInheritedAndOverridden) {
  ASSERT_EQ(setenv("SSG_SUPERVISOR_TEST_INHERITED", "from-parent", 1), 0);
  ASSERT_EQ(setenv("SSG_SUPERVISOR_TEST_OVERRIDDEN", "old", 1), 0);
  ChildSpec c = Sh("env",
                   "echo \"$SSG_SUPERVISOR_TEST_INHERITED $SSG_SUPERVISOR_TEST_OVERRIDDEN "
                   "$SSG_SUPERVISOR_TEST_ADDED\"");
  c.env = {{"SSG_SUPERVISOR_TEST_OVERRIDDEN", "new"}, {"SSG_SUPERVISOR_TEST_ADDED", "added"}};
  Captured io;
  const SupervisorResult r = Supervise({c}, io.Options(1.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(io.out.Text(), "[env] from-parent new added\n");
  unsetenv("SSG_SUPERVISOR_TEST_INHERITED");
  unsetenv("SSG_SUPERVISOR_TEST_OVERRIDDEN");
}

TEST(Supervise, ExecutableIsSearchedInPath) {
  ChildSpec c;
  c.name = "echo";
  c.argv = {"echo", "found", "in path"};
  Captured io;
  const SupervisorResult r = Supervise({c}, io.Options(1.0));
  EXPECT_EQ(r.exit_code, 0) << r.reason;
  EXPECT_EQ(io.out.Text(), "[echo] found in path\n");
}

TEST(Supervise, MissingExecutableExitsWith127AndSaysWhich) {
  for (const std::string exe : {"/nonexistent/ssg-no-such-program", "ssg-no-such-program"}) {
    ChildSpec c;
    c.name = "ghost";
    c.argv = {exe};
    Captured io;
    const SupervisorResult r = Supervise({c}, io.Options(1.0));
    EXPECT_EQ(r.exit_code, 127) << exe;
    EXPECT_EQ(r.exit_codes.at("ghost"), 127);
    const std::string err = io.err.Text();
    EXPECT_EQ(err.rfind("[ghost] ", 0), 0u) << err;
    EXPECT_NE(err.find("'" + exe + "'"), std::string::npos) << err;
    EXPECT_NE(err.find("No such file or directory"), std::string::npos) << err;
    EXPECT_EQ(io.out.Text(), "");
  }
}

TEST(Supervise, RejectsSpecsItCannotStart) {
  ChildSpec empty_argv;
  empty_argv.name = "nothing";
  EXPECT_THROW(Supervise({empty_argv}), Error);

  EXPECT_THROW(Supervise({Sh("twin", "true"), Sh("twin", "true")}), Error);
  EXPECT_THROW(Supervise({Sh("", "true")}), Error);
  EXPECT_THROW(Supervise({Sh("neg", "true", RestartPolicy::kAlways, -1)}), Error);

  SupervisorOptions bad_grace;
  bad_grace.stop_grace_s = -1.0;
  EXPECT_THROW(Supervise({Sh("ok", "true")}, bad_grace), Error);
}

TEST(Supervise, NoChildrenIsAnImmediateSuccess) {
  const SupervisorResult r = Supervise({});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.exit_codes.empty());
}

}  // namespace
}  // namespace ssg
