#pragma once

#include <vector>

#include <Eigen/Core>

#include "zonotope/box.h"
#include "zonotope/convex_prism.h"

namespace skyshield::shield {

/// Which recoverability sets condition (b) of the shield uses (DESIGN §3).
enum class RecoverySets {
  /// Ω_j = A_d^{−j}[(T ⊖ D_j) ⊕ (−E_j)]: the input sequence fixed in advance (InnerRecoverableSets). Sound,
  /// more conservative; any block dimension.
  kOpenLoop,
  /// P_j, the paper's backward reachable set with an input chosen at every step (paper eqs. 2, 11;
  /// FeedbackRecoverableSetBuilder). Exact; blocks of dimension ≤ 3 only.
  kFeedback,
};

/// "open_loop" or "feedback".
const char* RecoverySetsName(RecoverySets recovery);

/// Parameters of the reachability shield (paper §IV-D, DESIGN §3). All sets are in the coordinates of the
/// discrete linear model x_{t+1} = A_d x_t + B_d δu_t + w_t: state x = [p; v] ∈ R⁶, deviation input
/// δu = u − u_hover ∈ R³.
struct ShieldParams {
  /// N: the number of steps of the forward reachable set (paper eq. 12) and of the recoverability sets.
  int horizon_steps = 10;
  /// Half-widths of the target set T(x_t), a box centred at the current state (one per state coordinate).
  /// Default: the paper's stabilization tolerances, 0.075 m and 0.1 m/s (§V-B).
  Eigen::VectorXd target_half_widths = (Eigen::VectorXd(6) << 0.075, 0.075, 0.075, 0.1, 0.1, 0.1).finished();
  /// U in deviation coordinates (U − u_hover), one interval per input.
  zonotope::Box deviation_input_box = zonotope::Box(Eigen::VectorXd::Constant(3, -0.1), Eigen::VectorXd::Constant(3, 0.1));
  /// Indices of the position coordinates in the state (for the obstacle test), default {0, 1, 2}.
  std::vector<int> position_indices = {0, 1, 2};
  /// Half extents of the drone's axis-aligned footprint box around its centre, m (x, y, z).
  Eigen::Vector3d footprint_half_extents_m = Eigen::Vector3d(0.05, 0.05, 0.03);
  /// κ: the footprint is grown by κ times the state's position estimate standard deviation per axis
  /// (ReachabilityShield::SetPositionUncertainty), so that the obstacle test, which is about the estimated
  /// state, covers the true position too (DESIGN §3). >= 0; default 4 (a Gaussian error leaves ±4σ with
  /// probability 6e-5 per axis).
  double estimate_error_sigmas = 4.0;
  /// The unsafe regions Obs of paper eq. (14).
  std::vector<zonotope::ConvexPrism> obstacles;
  /// The recoverability sets of condition (b); open-loop by default (README "With the feedback recoverability
  /// sets": on the canyon the feedback sets gain little and cost a rebuild whenever W changes).
  RecoverySets recovery_sets = RecoverySets::kOpenLoop;
  /// With kFeedback: blocks of more states than this use the open-loop sets Ω_j instead (1 … 3, default 3: every
  /// block of the drone). Mixing is sound: both P_j and Ω_j are sets from which the block reaches its factor of T
  /// in exactly j steps, so the product over blocks with one j is a recoverability set of the whole system. The
  /// exact 3-D feedback sets are rebuilt whenever W changes, which is slow (README "The attitude-lag model").
  int feedback_max_block_states = 3;

  /// Checks sizes and ranges against a model with `state_dim` states and `input_dim` inputs.
  /// @throws std::invalid_argument horizon_steps not in [1, 200]; target_half_widths of the wrong size,
  ///         negative or non-finite; deviation_input_box of the wrong dimension; position_indices not three
  ///         distinct indices in range; footprint non-finite or negative; estimate_error_sigmas non-finite or
  ///         negative; recovery_sets not one of the enumerators; feedback_max_block_states not in [1, 3].
  void Validate(int state_dim, int input_dim) const;
};

}  // namespace skyshield::shield
