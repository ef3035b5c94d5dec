#include "stop_request.h"

#include <atomic>
#include <csignal>
#include <iostream>
#include <mutex>
#include <sys/syscall.h>
#include <unistd.h>

#include "util/signal_stop.h"

namespace skyshield::cli {
namespace {

std::atomic<bool> watching{false};
std::atomic<int> first_signal{0};  ///< 0: no request yet
// The gateway, as a pidfd: a signal through it can never reach another process that was given the pid after the
// gateway was reaped. Guarded, so that the fd is not closed (and its number reused) while a signal is sent.
std::mutex target_mutex;
int target_fd = -1;
pid_t target_pid = 0;

// The pidfd calls by number: Debian 12's glibc 2.36 declares them in <sys/pidfd.h> without C linkage.
int PidfdOpen(pid_t pid) { return static_cast<int>(syscall(SYS_pidfd_open, pid, 0)); }
int PidfdSendSignal(int fd, int signal) { return static_cast<int>(syscall(SYS_pidfd_send_signal, fd, signal, nullptr, 0)); }

void ForwardEmergencyStop(int signal) {
  std::lock_guard<std::mutex> lock(target_mutex);
  if (target_fd < 0) {
    std::cerr << "skyshield: signal " << signal << ": already stopping, no gateway here to stop at once\n";
    return;
  }
  std::cerr << "skyshield: signal " << signal << ": emergency stop (SIGUSR1 to the gateway, pid " << target_pid << ")\n";
  PidfdSendSignal(target_fd, SIGUSR1);
}

}  // namespace

void WatchStopSignals() {
  if (watching.exchange(true)) return;
  util::HandleEveryTerminationSignal([](int signal) {
    int none = 0;
    const bool first = first_signal.compare_exchange_strong(none, signal);
    if (signal == SIGHUP || (first && signal != SIGUSR1)) {
      if (first) std::cerr << "skyshield: signal " << signal << ": stopping the services (the gateway lands)\n";
      return;
    }
    ForwardEmergencyStop(signal);
  });
}

bool StopRequested() { return first_signal.load() != 0; }

int StopSignal() { return first_signal.load(); }

void SetEmergencyStopTarget(pid_t gateway) {
  std::lock_guard<std::mutex> lock(target_mutex);
  if (target_fd >= 0) close(target_fd);
  target_fd = gateway > 0 ? PidfdOpen(gateway) : -1;
  target_pid = target_fd >= 0 ? gateway : 0;
}

void ExitByTheStopSignal() {
  if (StopSignal() != SIGINT) return;
  std::cout.flush();
  std::cerr.flush();
  signal(SIGINT, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  raise(SIGINT);
}

}  // namespace skyshield::cli
