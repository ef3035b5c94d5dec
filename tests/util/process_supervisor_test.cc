// util::ProcessSupervisor: its children run in process groups of their own and get SIGHUP when the supervisor
// dies, so that a `skyshield fly` killed outright leaves no service flying (README "Operator tools").
#include <chrono>
#include <csignal>
#include <fstream>
#include <string>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "util/process_supervisor.h"

namespace skyshield::util {
namespace {

using namespace std::chrono_literals;

// A shell that records the signals it gets in `path` and exits on SIGTERM (or after 30 s).
ProcessSupervisor::Spec Recorder(const std::string& name, const std::string& path) {
  ProcessSupervisor::Spec spec;
  spec.name = name;
  spec.executable = "/bin/sh";
  spec.args = {"-c", "trap 'echo HUP >> " + path + "' HUP; trap 'echo TERM >> " + path +
                         "; exit 0' TERM; echo started >> " + path + "; i=0; while [ $i -lt 600 ]; do sleep 0.05; i=$((i+1)); done"};
  return spec;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool WaitForText(const std::string& path, const std::string& text, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (ReadAll(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(ProcessSupervisor, AChildLeadsAProcessGroupOfItsOwnAndIsFoundByName) {
  const std::string path = ::testing::TempDir() + "/supervisor-group-" + std::to_string(getpid());
  std::remove(path.c_str());
  ProcessSupervisor supervisor;
  const pid_t pid = supervisor.Start(Recorder("child", path));
  ASSERT_TRUE(WaitForText(path, "started", 10s));
  EXPECT_EQ(supervisor.pid("child"), pid);
  EXPECT_EQ(supervisor.pid("other"), 0);
  EXPECT_EQ(getpgid(pid), pid) << "the child shares a process group: a terminal's Ctrl-C would reach it";
  EXPECT_NE(getpgid(pid), getpgid(0));
  const auto exit = supervisor.Stop("child");
  ASSERT_TRUE(exit.has_value());
  EXPECT_EQ(exit->status, 0);
  EXPECT_NE(ReadAll(path).find("TERM"), std::string::npos);
  EXPECT_EQ(supervisor.pid("child"), 0);
  std::remove(path.c_str());
}

TEST(ProcessSupervisor, AChildGetsSighupWhenItsSupervisorIsKilled) {
  const std::string path = ::testing::TempDir() + "/supervisor-death-" + std::to_string(getpid());
  std::remove(path.c_str());
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  pid_t supervisor_pid = fork();
  ASSERT_GE(supervisor_pid, 0);
  if (supervisor_pid == 0) {
    // The supervisor's process: starts the child, says its pid, and waits to be killed.
    close(pipe_fds[0]);
    ProcessSupervisor supervisor;
    pid_t child = 0;
    try {
      child = supervisor.Start(Recorder("child", path));
    } catch (...) {
      _exit(3);
    }
    if (write(pipe_fds[1], &child, sizeof child) != static_cast<ssize_t>(sizeof child)) _exit(4);
    for (;;) pause();
  }
  close(pipe_fds[1]);
  // Whatever fails below, neither process outlives the test (a forked gtest in pause() would hold ctest's pipes).
  pid_t child = 0;
  struct Reaper {
    pid_t& supervisor;
    pid_t& child;
    ~Reaper() {
      if (supervisor > 0) {
        kill(supervisor, SIGKILL);
        waitpid(supervisor, nullptr, 0);
      }
      if (child > 0) kill(child, SIGKILL);
    }
  } reaper{supervisor_pid, child};
  ASSERT_EQ(read(pipe_fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  close(pipe_fds[0]);
  ASSERT_TRUE(WaitForText(path, "started", 10s));
  kill(supervisor_pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(supervisor_pid, &status, 0), supervisor_pid);
  reaper.supervisor = 0;
  // The orphan is told: SIGHUP (a stop request that never escalates), not left running unaware.
  EXPECT_TRUE(WaitForText(path, "HUP", 10s)) << "the child was not told its supervisor died: " << ReadAll(path);
  kill(child, SIGTERM);  // it is no child of ours now: init reaps it
  EXPECT_TRUE(WaitForText(path, "TERM", 10s));
  child = 0;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace skyshield::util
