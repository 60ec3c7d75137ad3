// End-to-end tests of the shipped simulation deployments run with `ssg run`, as a user
// runs them: the multi-process split gives the single-process trial, and a killed
// perception process is reported, restarted and the trial still succeeds.
//
// Each run gets a copy of the shipped file with one process appended: an
// ssg.util.trial_recorder on the wall clock (not a lock-step participant), which writes
// the task's outcome, its statuses and the ground-truth pose of the cube at the
// outcome's simulated time as one JSON line. Every test uses its own DDS domain
// (170-200, this helper's range).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using json = nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

std::string Dir() {
  static std::string d = [] {
    std::string t = testing::TempDir() + "/ssg_deployments_" + std::to_string(getpid());
    EXPECT_EQ(std::system(("mkdir -p " + t).c_str()), 0);
    return t;
  }();
  return d;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A copy of deployments/<name>.yaml with a trial recorder process appended (the
// process list is the last key of every simulation deployment).
std::string WithRecorder(const std::string& name, const std::string& out_file,
                         bool step_dispatch = false) {
  std::string text = Slurp(std::string(SSG_SOURCE_DIR) + "/deployments/" + name + ".yaml");
  if (step_dispatch) {
    // `dispatch: step` on every sim-clock process that does not say it already.
    std::string with;
    std::istringstream lines(text);
    std::string line;
    bool next_has_it = false;
    std::vector<std::string> all;
    while (std::getline(lines, line)) all.push_back(line);
    for (size_t i = 0; i < all.size(); ++i) {
      with += all[i] + "\n";
      next_has_it = i + 1 < all.size() && all[i + 1].rfind("    dispatch:", 0) == 0;
      if (all[i].rfind("    clock: sim", 0) == 0 && !next_has_it) with += "    dispatch: step\n";
    }
    text = with;
  }
  EXPECT_FALSE(text.empty()) << name;
  EXPECT_NE(text.rfind("\nprocesses:\n"), std::string::npos) << name;
  const std::string path = Dir() + "/" + name + ".yaml";
  std::ofstream(path) << text << (text.back() == '\n' ? "" : "\n")
                      << "  - name: recorder\n"
                         "    components:\n"
                         "      - name: recorder\n"
                         "        plugin: ssg.util.trial_recorder\n"
                         "        parameters: {object: cbox, out_file: "
                      << out_file << "}\n";
  return path;
}

// Starts `ssg args` in the repository root (the deployments' paths are relative to it).
pid_t SsgBackground(const std::string& args, const std::string& log) {
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(SSG_SOURCE_DIR) != 0) _exit(127);
    const std::string cmd = "exec " SSG_BIN " " + args + " > " + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Exit code, 128 + signal, or -1 after `timeout_s` (the run is then killed).
int WaitExit(pid_t pid, double timeout_s) {
  const auto end = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (SteadyClock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::seconds(6));
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

struct Trial {
  int exit_code = -1;
  double wall_s = 0;
  json record;  // the recorder's line; null if none
  std::string log;
};

json ReadRecord(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? json() : json::parse(last);
}

// A started trial: `ssg run` of the deployment with a recorder, on its own domain.
struct Started {
  pid_t pid;
  std::string out, log;
  SteadyClock::time_point t0;
};

Started StartTrial(const std::string& deployment, int domain, bool step_dispatch = false) {
  Started s;
  s.out = Dir() + "/" + deployment + ".jsonl";
  std::remove(s.out.c_str());
  const std::string file = WithRecorder(deployment, s.out, step_dispatch);
  s.log = Dir() + "/" + deployment + ".log";
  s.t0 = SteadyClock::now();
  s.pid = SsgBackground("run " + file + " --domain " + std::to_string(domain), s.log);
  return s;
}

Trial FinishTrial(const Started& s, double timeout_s = 200) {
  Trial t;
  t.exit_code = WaitExit(s.pid, timeout_s);
  t.wall_s = std::chrono::duration<double>(SteadyClock::now() - s.t0).count();
  t.record = ReadRecord(s.out);
  t.log = Slurp(s.log);
  return t;
}

// The cube's ground truth in a record: position [m] and orientation (x, y, z, w).
struct CubePose {
  std::vector<double> p, q;
};
CubePose Cube(const json& record) {
  const json& o = record.at("objects");
  EXPECT_EQ(o.size(), 1u);
  return CubePose{o.at(0).at("position_m").get<std::vector<double>>(),
                  o.at(0).at("orientation_xyzw").get<std::vector<double>>()};
}

double DistanceMm(const CubePose& a, const CubePose& b) {
  return std::hypot(a.p[0] - b.p[0], a.p[1] - b.p[1], a.p[2] - b.p[2]) * 1e3;
}

double AngleDeg(const CubePose& a, const CubePose& b) {
  double d = 0;
  for (int i = 0; i < 4; ++i) d += a.q[i] * b.q[i];
  return 2.0 * std::acos(std::min(1.0, std::abs(d))) * 180.0 / M_PI;
}

std::string Brief(const Trial& t) {
  return "exit code " + std::to_string(t.exit_code) + ", record " +
         (t.record.is_null() ? std::string("none") : t.record.dump()) + "\n--- log tail:\n" +
         t.log.substr(t.log.size() > 6000 ? t.log.size() - 6000 : 0);
}

// Real-time factor the simulator printed at its end ("real-time factor 5.87").
double RealTimeFactor(const std::string& log) {
  const auto at = log.rfind("real-time factor ");
  return at == std::string::npos ? -1 : std::atof(log.c_str() + at + 17);
}

// Every status with its stamp, without the planner's own timing ("planned in 0.10 ms").
std::vector<std::string> Statuses(const json& record) {
  std::vector<std::string> out;
  for (const auto& s : record.at("statuses")) {
    std::string t = s.get<std::string>();
    const auto planned = t.find(", planned in ");
    if (planned != std::string::npos) t = t.substr(0, planned);
    out.push_back(t);
  }
  return out;
}

// Each component of a deployment file as text without comments and blanks: "name" ->
// its plugin, parameters and remaps, minus the keys `skip` names.
std::map<std::string, std::string> ComponentBlocks(const std::string& file,
                                                   const std::vector<std::string>& skip) {
  std::map<std::string, std::string> blocks;
  std::istringstream in(Slurp(std::string(SSG_SOURCE_DIR) + "/deployments/" + file));
  std::string line, name;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (line.rfind("      - name: ", 0) == 0) {
      name = line.substr(14);
      name.erase(name.find_last_not_of(' ') + 1);
      continue;
    }
    if (line.rfind("  - name: ", 0) == 0) name.clear();  // a process: its keys are not a component's
    if (name.empty()) continue;
    bool skipped = false;
    for (const std::string& k : skip) skipped = skipped || line.find(k) != std::string::npos;
    if (skipped) continue;
    for (char c : line) {
      if (c != ' ') blocks[name] += c;
    }
  }
  return blocks;
}

// Tests that the split deployments run the components of deployments/sim.yaml with the
// same plugins, parameters and remaps (only the simulator's start-up keys added), so
// that a change to sim.yaml that is not carried over is caught here, by name.
TEST(SimDeploymentsTest, SplitDeploymentsRunTheComponentsOfSimYaml) {
  const std::vector<std::string> startup = {"wait_for_clock_readers", "start_timeout_s"};
  const auto one = ComponentBlocks("sim.yaml", startup);
  ASSERT_EQ(one.size(), 7u);
  for (const std::string split : {"sim-multiprocess.yaml", "two-hosts.yaml"}) {
    const auto other = ComponentBlocks(split, startup);
    EXPECT_EQ(other.size(), one.size()) << split;
    for (const auto& [name, block] : one) {
      const auto it = other.find(name);
      ASSERT_NE(it, other.end()) << split << " has no component '" << name << "'";
      EXPECT_EQ(it->second, block) << "component '" << name << "' differs between sim.yaml and "
                                   << split;
    }
  }
}

// Tests that deployments/sim-multiprocess.yaml (five lock-step processes, `dispatch:
// step`) gives the trial of deployments/sim.yaml (one process, with `dispatch: step`
// added) for the same seed to the bit: the same verdict, configuration and attempts,
// every task status at the same simulated time, the outcome at the same time and the
// cube's final pose equal in all 17 digits (docs/deployments.md, "sim-multiprocess.yaml":
// measured identical in every pair run; without step dispatch one pair in five was).
TEST(SimDeploymentsTest, MultiProcessTrialMatchesSingleProcess) {
  // With the kernel's default cap the receiver drops fragments of a 2.6 MB frame and
  // Cyclone repairs them after the next clock: the frame then comes a step late and the
  // runs part (docs/deployments.md, "Large samples across processes").
  const long rmem_max = std::atol(Slurp("/proc/sys/net/core/rmem_max").c_str());
  if (rmem_max < 4194304) {
    GTEST_SKIP() << "net.core.rmem_max is " << rmem_max
                 << ": a 2.6 MB depth frame cannot arrive whole before the next clock; raise "
                    "it (sysctl -w net.core.rmem_max=4194304) to run this test";
  }
  // Both at once (lock-step: the load does not change the trials, only their speed).
  const Started started_one = StartTrial("sim", 171, /*step_dispatch=*/true);
  const Started started_five = StartTrial("sim-multiprocess", 172);
  const Trial one = FinishTrial(started_one);
  const Trial five = FinishTrial(started_five);
  ASSERT_FALSE(one.record.is_null()) << Brief(one);
  ASSERT_FALSE(five.record.is_null()) << Brief(five);
  std::printf("single process: %.1f s wall, real-time factor %.2f; five processes: %.1f s wall, "
              "real-time factor %.2f\n",
              one.wall_s, RealTimeFactor(one.log), five.wall_s, RealTimeFactor(five.log));
  ASSERT_TRUE(one.record.at("outcome").get<bool>()) << Brief(one);
  ASSERT_TRUE(five.record.at("outcome").get<bool>()) << Brief(five);
  std::printf("one process: %s %s in %d attempt(s), config %s; five: %s %s in %d attempt(s)\n",
              one.record.at("success").get<bool>() ? "success" : "failure",
              one.record.at("failure").get<std::string>().c_str(),
              one.record.at("attempts").get<int>(), one.record.at("config").get<std::string>().c_str(),
              five.record.at("success").get<bool>() ? "success" : "failure",
              five.record.at("failure").get<std::string>().c_str(),
              five.record.at("attempts").get<int>());
  // The run's exit code is the task's verdict (0 success, 3 failed).
  EXPECT_EQ(one.exit_code, one.record.at("success").get<bool>() ? 0 : 3) << Brief(one);
  EXPECT_EQ(five.exit_code, five.record.at("success").get<bool>() ? 0 : 3) << Brief(five);
  EXPECT_EQ(one.record.at("success"), five.record.at("success"));
  EXPECT_EQ(one.record.at("failure"), five.record.at("failure"));
  EXPECT_EQ(one.record.at("config"), five.record.at("config"));
  EXPECT_EQ(one.record.at("attempts"), five.record.at("attempts"));
  EXPECT_EQ(Statuses(one.record), Statuses(five.record));
  EXPECT_EQ(one.record.at("outcome_stamp_ns"), five.record.at("outcome_stamp_ns"));
  const CubePose a = Cube(one.record), b = Cube(five.record);
  std::printf("cube %.6f mm and %.6f deg apart\n", DistanceMm(a, b), AngleDeg(a, b));
  EXPECT_EQ(a.p, b.p);  // to the bit (printed with 17 digits)
  EXPECT_EQ(a.q, b.q);
}

// The pid of the supervised child `ssg run ... --process NAME` whose parent is `parent`.
pid_t FindChild(pid_t parent, const std::string& process) {
  DIR* d = opendir("/proc");
  if (d == nullptr) return -1;
  pid_t found = -1;
  while (dirent* e = readdir(d)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::string cmdline = Slurp("/proc/" + std::to_string(pid) + "/cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find("--process " + process + " ") == std::string::npos &&
        cmdline.rfind("--process " + process) != cmdline.size() - 10 - process.size() - 1) {
      continue;
    }
    const std::string st = Slurp("/proc/" + std::to_string(pid) + "/stat");
    const auto close = st.rfind(')');
    if (close == std::string::npos) continue;
    int ppid = 0;
    char state = 0;
    if (std::sscanf(st.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent) {
      found = pid;
      break;
    }
  }
  closedir(d);
  return found;
}

// Waits until `log` holds `text`; false after `timeout_s`.
bool WaitForLog(const std::string& log, const std::string& text, double timeout_s) {
  const auto end = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  while (SteadyClock::now() < end) {
    if (Slurp(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Tests the fault of issue 8: the perception process is killed (SIGKILL) during the
// scoop. The simulator's barrier waits for the dead process until its lease expires
// (2 s in sim-multiprocess.yaml), then goes on without it; the supervisor restarts it
// (restart: on-failure) and it joins the lock-step; the task reports perception_lost
// and perception_restored on task_status, and the trial still succeeds, verifying with
// the restarted segmenter.
TEST(SimDeploymentsTest, KilledPerceptionIsReportedRestartedAndTheTrialSucceeds) {
  const std::string out = Dir() + "/fault.jsonl";
  std::remove(out.c_str());
  const std::string file = WithRecorder("sim-multiprocess", out);
  const std::string log = Dir() + "/fault.log";
  const pid_t run = SsgBackground("run " + file + " --domain 173", log);
  ASSERT_TRUE(WaitForLog(log, "scooping: descend", 120)) << Slurp(log);
  // `sh -c exec ssg ...`: `run` is the supervisor itself.
  const pid_t perception = FindChild(run, "perception");
  ASSERT_GT(perception, 0) << "no child '--process perception' of " << run;
  const auto killed_at = SteadyClock::now();
  ASSERT_EQ(kill(perception, SIGKILL), 0);
  const int code = WaitExit(run, 150);
  const std::string text = Slurp(log);
  const json record = ReadRecord(out);
  ASSERT_FALSE(record.is_null()) << text;
  std::printf("run ended %.1f s after the kill\n",
              std::chrono::duration<double>(SteadyClock::now() - killed_at).count());
  // The supervisor saw the kill and restarted the process.
  EXPECT_NE(text.find("[supervisor] process 'perception' was killed by SIGKILL"), std::string::npos) << text;
  // The barrier went on without the dead reader (and says after how long).
  const auto went = text.find("reader(s) of 'clock' went away while step");
  ASSERT_NE(went, std::string::npos) << text;
  std::printf("%s\n", text.substr(went, text.find('\n', went) - went).c_str());
  bool lost = false, restored = false;
  for (const auto& s : record.at("statuses")) {
    const std::string t = s.get<std::string>();
    lost = lost || t.find("perception_lost: ") != std::string::npos;
    restored = restored || (lost && t.find("perception_restored: ") != std::string::npos);
    if (t.find("perception_") != std::string::npos) std::printf("task_status: %s\n", t.c_str());
  }
  EXPECT_TRUE(lost) << record.dump();
  EXPECT_TRUE(restored) << record.dump();
  EXPECT_TRUE(record.at("success").get<bool>()) << record.dump() << "\n" << text;
  EXPECT_EQ(code, 0) << text;
}

}  // namespace
