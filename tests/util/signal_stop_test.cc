// util::StopOnTerminationSignals: SIGHUP is a stop request, except in a process that started with it ignored
// (`nohup`), which keeps ignoring it (a blocked signal is never discarded, so taking it there would stop the
// process at logout).
#include <chrono>
#include <csignal>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "util/signal_stop.h"

namespace skyshield::util {
namespace {

// In a child process: SIGHUP ignored first if `ignore_hangup`, then StopOnTerminationSignals, then SIGHUP and,
// 300 ms later, SIGTERM to itself. Returns the signal the handler was called with (-1: none, or the child failed).
int FirstSignalTaken(bool ignore_hangup) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(fds[0]);
    if (ignore_hangup) signal(SIGHUP, SIG_IGN);
    const int out = fds[1];
    StopOnTerminationSignals([out](int taken) {
      if (write(out, &taken, sizeof taken) != static_cast<ssize_t>(sizeof taken)) _exit(3);
      _exit(0);
    });
    kill(getpid(), SIGHUP);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(getpid(), SIGTERM);
    std::this_thread::sleep_for(std::chrono::seconds(10));
    _exit(4);
  }
  close(fds[1]);
  int taken = -1;
  if (read(fds[0], &taken, sizeof taken) != static_cast<ssize_t>(sizeof taken)) taken = -1;
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? taken : -1;
}

TEST(SignalStop, SighupIsAStopRequest) { EXPECT_EQ(FirstSignalTaken(false), SIGHUP); }

TEST(SignalStop, SighupIgnoredAtStartStaysIgnoredAndSigtermStillStops) { EXPECT_EQ(FirstSignalTaken(true), SIGTERM); }

}  // namespace
}  // namespace skyshield::util
