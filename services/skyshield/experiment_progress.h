#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include "config/scenario.h"

namespace skyshield::cli {

/// What the progress bar of `skyshield experiment` shows for the flight in the air: fed from the live topics
/// (any thread), rendered by the waiting thread.
class ExperimentProgress {
 public:
  struct Snapshot {
    config::ShieldMode mode = config::ShieldMode::kLearned;
    int flight = 0;       ///< 1-based
    int flights = 0;      ///< per mode
    int flight_number = 0;  ///< 1-based over the whole experiment
    int total_flights = 0;
    uint64_t seed = 0;
    int plan_index = 0;
    int plan_length = 0;
    bool plan_complete = false;
    double y_m = 0.0;
    double sim_time_s = 0.0;
    int64_t verdicts = 0;  ///< verdicts on proposals so far
    int64_t safe = 0;
  };

  /// Starts a new flight (clears the counts).
  void BeginFlight(config::ShieldMode mode, int flight, int flights, int flight_number, int total_flights, uint64_t seed,
                   int plan_length);
  void OnState(double y_m, double sim_time_s);
  void OnGoal(int plan_index, bool plan_complete);
  void OnVerdict(bool proposal_received, bool safe);
  Snapshot Take() const;

  /// One line, e.g. "[3/10] learned 1/5 seed 1 [########------------] goal 12/43 y 0.95 m  t 120 s  safe 41.2 %".
  /// `width` is the bar's character count.
  static std::string Render(const Snapshot& s, int width = 24);

 private:
  mutable std::mutex mutex_;
  Snapshot s_;
};

}  // namespace skyshield::cli
