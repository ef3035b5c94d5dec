#include "util/signal_stop.h"

#include <csignal>
#include <pthread.h>
#include <thread>

namespace skyshield::util {

void StopOnTerminationSignals(std::function<void(int signal)> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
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
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, on_signal = std::move(on_signal)]() {
    int signal = 0;
    while (sigwait(&set, &signal) == 0) on_signal(signal);
  }).detach();
}

}  // namespace skyshield::util
