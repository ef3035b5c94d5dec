#pragma once

// A synthetic lockstep (or real-time) run of the safety verifier, for replay tests: a discrete-event simulation of the live
// node (the core polled after every sample and at its deadline, as SafetyVerifierNode does) with a gateway
// that publishes state(k+1) 1 ms after command(k), a mission, a policy and a predictor whose samples arrive at
// fixed offsets after the state, some missing and one late. The recorder sees every sample up to 0.4 ms after
// the verifier (seeded jitter, less than the 1 ms spacing of the inputs, so their order is kept).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "loop/loop_sample.h"

namespace skyshield::synthetic {

struct SyntheticRun {
  std::string scenario_text;
  config::Scenario scenario;
  /// Everything the recorder received, in receive order (receive times in ns of CLOCK_REALTIME).
  std::vector<loop::TimedSample> recorded;
  uint64_t steps = 0;
  uint64_t safe_commands = 0;
  uint64_t replaced_commands = 0;
  uint64_t no_proposal_commands = 0;
  std::map<std::string, uint64_t> reasons;  ///< Command.reason → count
};

/// The canyon scenario (deploy/scenarios/canyon.textproto), the world its walls, `steps` steps through the
/// canyon entrance with proposals alternating between cautious and aggressive.
/// With `real_time` the gateway publishes a state every control period (20 ms) whatever the commands, and
/// the verifier decides 5 ms after each state at the latest.
SyntheticRun MakeSyntheticRun(const std::string& source_dir, uint64_t steps = 60, uint32_t seed = 1, bool real_time = false);

/// Rewrites the bounds sample of step k before it is sent (its drone, seq and stamp are set; kind, lower, upper,
/// mean, std_dev may be changed), and whether it is sent (`send` comes set to MakeSyntheticRun's pattern: false
/// on steps 5–6 and 30–37).
using BoundsRewrite = std::function<void(uint64_t k, const config::Scenario& scenario, loop::BoundsSample& bounds, bool& send)>;

/// MakeSyntheticRun (lockstep) with the predictor's bounds rewritten by `rewrite` (e.g. a DLU's μ̂ ± kσ̂ or the
/// worst case, every step or with the usual gaps).
SyntheticRun MakeSyntheticRunWithBounds(const std::string& source_dir, uint64_t steps, uint32_t seed, const BoundsRewrite& rewrite);

}  // namespace skyshield::synthetic
