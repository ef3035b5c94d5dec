#include "crtp_sim/copter_runner.h"

#include <chrono>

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
  return counters_;
}

}  // namespace skyshield::crtp_sim
