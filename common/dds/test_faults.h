#pragma once

#include <string>

namespace skyshield::dds {

/// Test-only fault injection (README "Chaos test"): off unless its environment variable is set, and never set by
/// any of the project's tools. `SKYSHIELD_TEST_FAULT_DELAY_MS=MAX` makes every sample a service's posting readers
/// (PostingReader, SourcedPostingReader, OneWriterReader) receive wait a random 0..MAX ms on the DDS thread
/// before it is handed to the service's loop: delayed samples without netem (which this machine's kernel lacks).
/// The chaos test sets it; a deployment must not.
inline constexpr const char* kFaultDelayVariable = "SKYSHIELD_TEST_FAULT_DELAY_MS";
/// The largest delay accepted, in ms.
inline constexpr int kMaxFaultDelayMs = 1000;

/// The variable's value as a delay in ms: a whole number 0..kMaxFaultDelayMs (0: off).
/// @throws util::InputError naming the variable for anything else (empty, signs, units, out of range).
int ParseFaultDelayMs(const std::string& value);

/// Reads kFaultDelayVariable once at a service's start-up (dds::RunServiceMain, before any reader exists) and
/// logs a warning when the fault is on. Unset: off.
/// @throws util::InputError for a bad value (exit 2 in every service).
void ConfigureTestFaultsFromEnvironment();

/// Sets the largest delay directly (unit tests); 0 turns the fault off.
/// @throws std::invalid_argument outside 0..kMaxFaultDelayMs.
void SetFaultDelayMaxMs(int max_ms);
/// The largest delay in force, ms (0: off).
int FaultDelayMaxMs();

/// Sleeps a uniformly random 0..FaultDelayMaxMs() ms (microsecond steps) when the fault is on; otherwise returns
/// at once (one relaxed atomic load). Called by the posting readers on the DDS thread for each sample.
void DelaySampleForTest();

}  // namespace skyshield::dds
