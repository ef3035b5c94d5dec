#include "shield/safety_verdict.h"

namespace skyshield::shield {

const char* ToString(SafetyReason reason) {
  switch (reason) {
    case SafetyReason::kSafe: return "safe";
    case SafetyReason::kObstacle: return "obstacle";
    case SafetyReason::kNotRecoverable: return "not_recoverable";
    case SafetyReason::kInputOutsideU: return "input_outside_u";
    case SafetyReason::kInvalidInput: return "invalid_input";
    case SafetyReason::kInternalError: return "internal_error";
  }
  return "internal_error";
}

}  // namespace skyshield::shield
