#pragma once

// Runs a SimulatedCopter on the copter's end of a link (radio::CopterPort: the UDP listener of `skyshield
// sim-copter`, or an in-process pair in tests): every packet from the host goes to Handle, the replies back; in
// between, Tick sends the log data that is due. One thread; the copter is touched only from it while running.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include "crtp_sim/simulated_copter.h"
#include "radio/copter_port.h"
#include "util/latency_stats.h"

namespace skyshield::crtp_sim {

struct RunnerCounters {
  uint64_t received = 0;      ///< packets from the host
  uint64_t sent = 0;          ///< packets to the host
  uint64_t send_failures = 0; ///< the port could not send (no host known yet, closed)
  /// Intervals between consecutive attitude (RPYT) setpoints with thrust as they arrived here, ms: the host's
  /// setpoint stream as the copter sees it (its jitter); gaps over 1 s and zero-thrust (arming) setpoints left out.
  double setpoint_interval_ms_p50 = 0, setpoint_interval_ms_p99 = 0, setpoint_interval_ms_max = 0;
  uint64_t setpoint_intervals = 0;
};

class CopterRunner {
 public:
  /// Starts the loop at once. `copter` and `port` must outlive the runner.
  CopterRunner(SimulatedCopter& copter, radio::CopterPort& port);
  ~CopterRunner();
  CopterRunner(const CopterRunner&) = delete;
  CopterRunner& operator=(const CopterRunner&) = delete;

  /// Ends the loop and joins it; idempotent. The copter may be read after.
  void Stop();
  /// A snapshot (locks the loop between two packets).
  CopterSummary Summary();
  CopterCounters CopterCountersNow();
  RunnerCounters counters();

 private:
  void Loop();
  void SendAll(const std::vector<radio::Packet>& packets);

  SimulatedCopter& copter_;
  radio::CopterPort& port_;
  std::mutex mutex_;  ///< the copter, between the loop and the snapshots
  RunnerCounters counters_;
  util::LatencyStats setpoint_intervals_ms_{1 << 16};
  std::optional<Clock::time_point> last_setpoint_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace skyshield::crtp_sim
