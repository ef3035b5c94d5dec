#include "experiment_progress.h"

#include <algorithm>
#include <cstdio>

namespace skyshield::cli {

void ExperimentProgress::BeginFlight(config::ShieldMode mode, int flight, int flights, int flight_number, int total_flights,
                                     uint64_t seed, int plan_length) {
  std::lock_guard<std::mutex> lock(mutex_);
  s_ = Snapshot{};
  s_.mode = mode;
  s_.flight = flight;
  s_.flights = flights;
  s_.flight_number = flight_number;
  s_.total_flights = total_flights;
  s_.seed = seed;
  s_.plan_length = plan_length;
}

void ExperimentProgress::OnState(double y_m, double sim_time_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  s_.y_m = y_m;
  s_.sim_time_s = std::max(s_.sim_time_s, sim_time_s);
}

void ExperimentProgress::OnGoal(int plan_index, bool plan_complete) {
  std::lock_guard<std::mutex> lock(mutex_);
  s_.plan_index = std::max(s_.plan_index, plan_index);
  s_.plan_complete = s_.plan_complete || plan_complete;
}

void ExperimentProgress::OnVerdict(bool proposal_received, bool safe) {
  if (!proposal_received) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++s_.verdicts;
  s_.safe += safe ? 1 : 0;
}

ExperimentProgress::Snapshot ExperimentProgress::Take() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return s_;
}

std::string ExperimentProgress::Render(const Snapshot& s, int width) {
  const int last = std::max(1, s.plan_length - 1);
  const double done = s.plan_complete ? 1.0 : std::clamp(static_cast<double>(s.plan_index) / last, 0.0, 1.0);
  const int filled = static_cast<int>(done * width + 0.5);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(std::max(0, width - filled)), '-');
  char safe[32] = "safe   n/a";
  if (s.verdicts > 0) std::snprintf(safe, sizeof(safe), "safe %5.1f %%", 100.0 * static_cast<double>(s.safe) / static_cast<double>(s.verdicts));
  char line[256];
  std::snprintf(line, sizeof(line), "[%d/%d] %s %d/%d seed %llu [%s] goal %d/%d y %5.2f m  t %4.0f s  %s", s.flight_number,
                s.total_flights, config::ShieldModeName(s.mode), s.flight, s.flights, static_cast<unsigned long long>(s.seed), bar.c_str(),
                s.plan_index, last, s.y_m, s.sim_time_s, safe);
  return line;
}

}  // namespace skyshield::cli
