#include "shield/shield_params.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace skyshield::shield {

const char* RecoverySetsName(RecoverySets recovery) {
  return recovery == RecoverySets::kFeedback ? "feedback" : "open_loop";
}

void ShieldParams::Validate(int state_dim, int input_dim) const {
  if (horizon_steps < 1 || horizon_steps > 200) {
    throw std::invalid_argument("ShieldParams: horizon_steps must be in [1, 200], got " + std::to_string(horizon_steps));
  }
  if (target_half_widths.size() != state_dim) {
    throw std::invalid_argument("ShieldParams: target_half_widths has " + std::to_string(target_half_widths.size()) +
                                " entries, the state has " + std::to_string(state_dim));
  }
  if (!target_half_widths.allFinite() || (target_half_widths.array() < 0.0).any()) {
    throw std::invalid_argument("ShieldParams: target_half_widths must be finite and non-negative");
  }
  if (deviation_input_box.dimension() != input_dim) {
    throw std::invalid_argument("ShieldParams: deviation_input_box has dimension " +
                                std::to_string(deviation_input_box.dimension()) + ", the model has " +
                                std::to_string(input_dim) + " inputs");
  }
  std::set<int> distinct(position_indices.begin(), position_indices.end());
  if (position_indices.size() != 3 || distinct.size() != 3 || *distinct.begin() < 0 || *distinct.rbegin() >= state_dim) {
    throw std::invalid_argument("ShieldParams: position_indices must be three distinct state indices in [0, " +
                                std::to_string(state_dim) + ")");
  }
  if (!footprint_half_extents_m.allFinite() || (footprint_half_extents_m.array() < 0.0).any()) {
    throw std::invalid_argument("ShieldParams: footprint_half_extents_m must be finite and non-negative");
  }
  if (!std::isfinite(estimate_error_sigmas) || estimate_error_sigmas < 0.0) {
    throw std::invalid_argument("ShieldParams: estimate_error_sigmas must be finite and >= 0, got " +
                                std::to_string(estimate_error_sigmas));
  }
  if (recovery_sets != RecoverySets::kOpenLoop && recovery_sets != RecoverySets::kFeedback) {
    throw std::invalid_argument("ShieldParams: recovery_sets must be kOpenLoop or kFeedback, got " +
                                std::to_string(static_cast<int>(recovery_sets)));
  }
  if (feedback_max_block_states < 1 || feedback_max_block_states > 3) {
    throw std::invalid_argument("ShieldParams: feedback_max_block_states must be in [1, 3], got " +
                                std::to_string(feedback_max_block_states));
  }
}

}  // namespace skyshield::shield
