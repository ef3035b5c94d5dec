#pragma once

// The text form of radio::LinkFaults, for the gateway's test-only fault hook SKYSHIELD_TEST_LINK_FAULTS (README
// "Flying a real Crazyflie": how the radio path's tests inject loss, delay and reordering at the link):
//   loss=0.03,delay_ms=2,jitter_ms=2,reorder=0.02,seed=7
// Every key optional (defaults: no fault, seed 1), each at most once.

#include <cstdint>
#include <string>

#include "radio/in_process_link.h"

namespace skyshield::radio {

struct LinkFaultsSetting {
  LinkFaults faults;
  uint64_t seed = 1;
};

/// @throws std::invalid_argument naming the key and value: an unknown or repeated key, a value that is no number,
///         loss or reorder outside [0, 1], a negative or over-10-s delay or jitter.
LinkFaultsSetting ParseLinkFaults(const std::string& text);

}  // namespace skyshield::radio
