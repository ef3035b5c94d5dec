#pragma once

#include <optional>
#include <string>

#include "loop/loop_sample.h"

// The services' validation of a decoded sample, for any topic: what fuzz_cdr_decode runs after decoding, and
// what the seed writer demands of its seeds.

namespace skyshield::fuzz {

/// The loop::Check* of the sample's topic for drone `drone_id` (commands inside the input box [0, 0.6] N ×
/// [−0.5, 0.5] rad²): std::nullopt for a valid sample, else the reason. `health` has no Check*: always valid.
/// Never throws.
std::optional<std::string> CheckLoopSample(const loop::LoopSample& sample, const std::string& drone_id);

}  // namespace skyshield::fuzz
