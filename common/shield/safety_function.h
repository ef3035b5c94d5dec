#pragma once

#include <Eigen/Core>

#include "shield/safety_verdict.h"
#include "zonotope/box.h"

namespace skyshield::shield {

/// The safety function φ(x, u) ∈ {0, 1} of paper eq. (5)/(14): the interface every shield criterion
/// implements (the paper's recoverability criterion now; a verified-backup criterion can be added beside it).
class SafetyFunction {
 public:
  virtual ~SafetyFunction() = default;

  /// φ(x, δu) under the per-step disturbance box W. Never throws: bad input, exceptions and non-finite
  /// intermediate values all give an unsafe verdict (the shield fails closed).
  /// @param x        current state, R^n.
  /// @param delta_u  proposed action in deviation coordinates δu = u − u_hover, R^m.
  /// @param W        per-step disturbance box, dimension n (from the DLU or the worst case).
  virtual SafetyVerdict Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                 const zonotope::Box& W) const noexcept = 0;
};

}  // namespace skyshield::shield
