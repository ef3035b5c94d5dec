#pragma once

#include <string>

namespace skyshield::shield {

/// Why the safety function φ(x, u) (paper eq. 14) returned what it returned.
enum class SafetyReason {
  kSafe,              ///< φ = 1: every Z_k avoids the obstacles and lies in some Ω_j.
  kObstacle,          ///< Z_k ⊕ footprint intersects an obstacle at step `step`.
  kNotRecoverable,    ///< Z_k is contained in no Ω_j, j ≤ N (step `step`).
  kInputOutsideU,     ///< the proposed action is not in U.
  kInvalidInput,      ///< non-finite or malformed state, action or disturbance set.
  kInternalError,     ///< an exception or non-finite intermediate value: fail closed.
};

/// Stable lower-case name of a reason ("safe", "obstacle", "not_recoverable", ...), used on the wire and in JSON.
const char* ToString(SafetyReason reason);

/// The safety function's answer with the evidence for an unsafe verdict.
struct SafetyVerdict {
  bool safe = false;
  SafetyReason reason = SafetyReason::kInternalError;
  int step = -1;             ///< the horizon step k of the first failure, −1 if not step-specific.
  int obstacle_index = -1;   ///< index into ShieldParams::obstacles for kObstacle, else −1.
  std::string detail;        ///< human-readable explanation for unsafe verdicts; empty when safe.

  static SafetyVerdict Safe() { return SafetyVerdict{true, SafetyReason::kSafe, -1, -1, {}}; }
  static SafetyVerdict Unsafe(SafetyReason reason, std::string detail, int step = -1, int obstacle_index = -1) {
    return SafetyVerdict{false, reason, step, obstacle_index, std::move(detail)};
  }
};

}  // namespace skyshield::shield
