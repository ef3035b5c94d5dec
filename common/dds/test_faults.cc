#include "dds/test_faults.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "util/input_error.h"

namespace skyshield::dds {
namespace {

std::atomic<int> g_delay_max_ms{0};

}  // namespace

int ParseFaultDelayMs(const std::string& value) {
  const auto refuse = [&value] {
    return util::InputError(kFaultDelayVariable, "expected a whole number of milliseconds 0.." +
                                                     std::to_string(kMaxFaultDelayMs) + ", got \"" + value + "\"");
  };
  if (value.empty() || value.size() > 4) throw refuse();
  int ms = 0;
  for (const char c : value) {
    if (c < '0' || c > '9') throw refuse();
    ms = ms * 10 + (c - '0');
  }
  if (ms > kMaxFaultDelayMs) throw refuse();
  return ms;
}

void ConfigureTestFaultsFromEnvironment() {
  const char* value = std::getenv(kFaultDelayVariable);
  if (value == nullptr) return;
  SetFaultDelayMaxMs(ParseFaultDelayMs(value));
  if (FaultDelayMaxMs() > 0) {
    spdlog::warn("test fault on ({}): every received sample waits a random 0..{} ms before it is handled",
                 kFaultDelayVariable, FaultDelayMaxMs());
  }
}

void SetFaultDelayMaxMs(int max_ms) {
  if (max_ms < 0 || max_ms > kMaxFaultDelayMs) {
    throw std::invalid_argument("fault delay must be 0.." + std::to_string(kMaxFaultDelayMs) + " ms, got " +
                                std::to_string(max_ms));
  }
  g_delay_max_ms.store(max_ms, std::memory_order_relaxed);
}

int FaultDelayMaxMs() { return g_delay_max_ms.load(std::memory_order_relaxed); }

void DelaySampleForTest() {
  const int max_ms = g_delay_max_ms.load(std::memory_order_relaxed);
  if (max_ms <= 0) return;
  // One generator per DDS thread: no lock on the receive path.
  thread_local std::minstd_rand random(std::random_device{}());
  std::uniform_int_distribution<int> delay_us(0, max_ms * 1000);
  std::this_thread::sleep_for(std::chrono::microseconds(delay_us(random)));
}

}  // namespace skyshield::dds
