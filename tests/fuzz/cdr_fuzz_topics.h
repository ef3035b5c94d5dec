#pragma once

#include <array>
#include <cstdint>
#include <string>

// The topic a fuzz_cdr_decode input is decoded as: its first byte (modulo the number of topics) indexes
// kCdrFuzzTopics; the rest of the input is the CDR payload. The seed writer uses the same table.

namespace skyshield::fuzz {

/// The nine topics of idl/skyshield.idl, in the order of loop::LoopSample's alternatives.
inline constexpr std::array<const char*, 9> kCdrFuzzTopics = {
    "state", "goal", "action_proposal", "disturbance_bounds", "command", "world", "truth", "health", "mocap_pose"};

/// The topic selected by an input's first byte.
std::string CdrFuzzTopic(uint8_t selector);

/// The first byte that selects `topic`.
/// @throws std::invalid_argument if `topic` is not in kCdrFuzzTopics.
uint8_t CdrFuzzSelector(const std::string& topic);

}  // namespace skyshield::fuzz
