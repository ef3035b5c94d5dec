#pragma once

// Small synthetic flights for the experiment's measures: a straight walk up the y axis with a chosen verdict
// per step, written as the topics would carry it (state, goal, proposal, bounds, command, truth, world), so that
// every measure has a hand-computable value.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "loop/loop_sample.h"

namespace skyshield::testing {

struct SyntheticFlightSpec {
  std::string drone_id = "cf1";
  int steps = 100;
  double y0_m = 1.0;
  double dy_per_step_m = 0.01;            ///< y_k = y0 + k · dy (x = 0, z = 0.5, v = (0, dy/dt, 0))
  std::function<bool(int)> safe = [](int) { return true; };    ///< verdict of step k
  std::function<bool(int)> trained = [](int) { return true; };  ///< whether the policy trained on step k−1
  std::function<double(int)> vy_offset = [](int) { return 0.0; };  ///< added to the measured vy of step k
  double bound_vy = 0.01;                 ///< bounds ±bound_vy on vy, ±1 elsewhere (cover everything else)
  uint64_t goal_every = 25;               ///< a new goal every this many steps
  int64_t start_ns = 1'700'000'000'000'000'000;
};

/// The samples of the flight in the order the recorder would receive them. The applied input of every step is
/// hover, so w_k = x_{k+1} − A_d x_k exactly: position components 0, vy component 0 (constant velocity).
std::vector<loop::TimedSample> MakeSyntheticFlight(const SyntheticFlightSpec& spec, const config::Scenario& scenario);

/// deploy/scenarios/canyon_small.textproto of the source tree.
config::Scenario SmallCanyon();
std::string SmallCanyonPath();

}  // namespace skyshield::testing
