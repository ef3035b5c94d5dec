#include "util/signal_stop.h"

#include <csignal>
#include <pthread.h>
#include <thread>

namespace skyshield::util {
namespace {

// SIGHUP is taken only where it is not ignored: a blocked signal is never discarded, so taking it under `nohup`
// (which ignores it) would stop the process at logout, the one thing nohup is for.
void AddHangupUnlessIgnored(sigset_t& set) {
  struct sigaction current {};
  if (sigaction(SIGHUP, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) return;
  sigaddset(&set, SIGHUP);
}

}  // namespace

void StopOnTerminationSignals(std::function<void(int signal)> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  AddHangupUnlessIgnored(set);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, on_signal = std::move(on_signal)]() {
    int signal = 0;
    if (sigwait(&set, &signal) == 0) on_signal(signal);
  }).detach();
}

void HandleEveryTerminationSignal(std::function<void(int signal)> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  AddHangupUnlessIgnored(set);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, on_signal = std::move(on_signal)]() {
    int signal = 0;
    while (sigwait(&set, &signal) == 0) on_signal(signal);
  }).detach();
}

}  // namespace skyshield::util
