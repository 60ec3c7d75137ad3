#include "ssg/experiment/trial_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

namespace ssg::experiment {
namespace {

// An experiment killed with SIGKILL cannot kill its trials: they die with it (the
// parent-death signal), instead of living on and holding their DDS domains.
TEST(TrialRunnerTest, ATrialDiesWithItsKilledExperiment) {
  // This test process adopts the orphaned trial, so that it can reap it and see it end.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  const std::string pid_file = testing::TempDir() + "/trial_runner_" + std::to_string(getpid());
  std::remove(pid_file.c_str());
  const pid_t experiment = fork();
  ASSERT_GE(experiment, 0);
  if (experiment == 0) {
    TrialRunner runner(1);
    runner.Run(
        1,
        [&](size_t, int) {
          ChildSpec spec;
          spec.argv = {"/bin/sh", "-c", "echo $$ > " + pid_file + "; exec sleep 30"};
          spec.stdout_path = spec.stderr_path = "/dev/null";
          spec.wall_timeout_s = 60;
          return spec;
        },
        [](size_t, const ChildResult&) {}, [] { return false; });
    _exit(0);
  }
  pid_t trial = 0;
  for (int i = 0; i < 500 && trial <= 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream(pid_file) >> trial;
  }
  ASSERT_GT(trial, 0) << "the trial did not start";
  ASSERT_EQ(kill(experiment, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(experiment, &status, 0), experiment);
  // Reparented to this process; it must end at once, not after its 30 s.
  pid_t reaped = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (reaped != trial && std::chrono::steady_clock::now() < deadline) {
    reaped = waitpid(trial, &status, WNOHANG);
    if (reaped != trial) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (reaped != trial) kill(trial, SIGKILL);
  ASSERT_EQ(reaped, trial) << "the trial outlived its experiment";
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  std::remove(pid_file.c_str());
}

}  // namespace
}  // namespace ssg::experiment
