#include "stop_request.h"

#include <atomic>
#include <csignal>
#include <iostream>

#include "util/signal_stop.h"

namespace skyshield::cli {
namespace {

std::atomic<bool> watching{false};
std::atomic<bool> requested{false};
std::atomic<pid_t> emergency_target{0};

}  // namespace

void WatchStopSignals() {
  if (watching.exchange(true)) return;
  util::HandleEveryTerminationSignal([](int signal) {
    const bool again = requested.exchange(true);
    if (signal == SIGHUP || (!again && signal != SIGUSR1)) {
      if (!again) std::cerr << "skyshield: signal " << signal << ": stopping the services (the gateway lands)\n";
      return;
    }
    const pid_t gateway = emergency_target.load();
    if (gateway > 0) {
      std::cerr << "skyshield: signal " << signal << ": emergency stop (SIGUSR1 to the gateway, pid " << gateway << ")\n";
      kill(gateway, SIGUSR1);
    } else {
      std::cerr << "skyshield: signal " << signal << ": already stopping, no gateway here to stop at once\n";
    }
  });
}

bool StopRequested() { return requested.load(); }

void SetEmergencyStopTarget(pid_t gateway) { emergency_target.store(gateway); }

}  // namespace skyshield::cli
