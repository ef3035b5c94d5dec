#include "crtp_sim/copter_runner.h"

#include <chrono>

#include "crtp/commander_packets.h"

namespace skyshield::crtp_sim {

CopterRunner::CopterRunner(SimulatedCopter& copter, radio::CopterPort& port) : copter_(copter), port_(port) {
  thread_ = std::thread([this] { Loop(); });
}

CopterRunner::~CopterRunner() { Stop(); }

void CopterRunner::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void CopterRunner::SendAll(const std::vector<radio::Packet>& packets) {
  for (const radio::Packet& packet : packets) {
    if (port_.Send(packet)) {
      ++counters_.sent;
    } else {
      ++counters_.send_failures;
    }
  }
}

void CopterRunner::Loop() {
  while (!stop_) {
    // 1 ms: the copter's log data goes out within a millisecond of its deadline (the firmware's log task runs on
    // a 1 ms tick too, log.c).
    std::optional<radio::Packet> packet = port_.Receive(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    if (packet) {
      ++counters_.received;
      // Only attitude setpoints with thrust: the arming setpoint's gap is no jitter.
      const auto rpyt = crtp::DecodeRpytSetpoint(crtp::AsSpan(*packet));
      if (rpyt.ok() && rpyt.value().thrust != 0) {
        if (last_setpoint_) {
          const double ms = std::chrono::duration<double, std::milli>(now - *last_setpoint_).count();
          if (ms <= 1000.0) setpoint_intervals_ms_.Add(ms);
        }
        last_setpoint_ = now;
      }
      SendAll(copter_.Handle(*packet, now));
    } else {
      SendAll(copter_.Tick(now));
    }
  }
}

CopterSummary CopterRunner::Summary() {
  std::lock_guard<std::mutex> lock(mutex_);
  return copter_.Summary();
}

CopterCounters CopterRunner::CopterCountersNow() {
  std::lock_guard<std::mutex> lock(mutex_);
  return copter_.counters();
}

RunnerCounters CopterRunner::counters() {
  std::lock_guard<std::mutex> lock(mutex_);
  RunnerCounters c = counters_;
  c.setpoint_interval_ms_p50 = setpoint_intervals_ms_.Percentile(50);
  c.setpoint_interval_ms_p99 = setpoint_intervals_ms_.Percentile(99);
  c.setpoint_interval_ms_max = setpoint_intervals_ms_.Max();
  c.setpoint_intervals = setpoint_intervals_ms_.total_count();
  return c;
}

}  // namespace skyshield::crtp_sim
