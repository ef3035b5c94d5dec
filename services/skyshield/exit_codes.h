#pragma once

namespace skyshield::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   ///< the job ran and failed (e.g. a service died, a flight collided).
inline constexpr int kExitBadInput = 2;  ///< malformed input: arguments, files, cases.

}  // namespace skyshield::cli
