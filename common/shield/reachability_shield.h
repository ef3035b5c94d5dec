#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "shield/block_structure.h"
#include "shield/reachable_sets.h"
#include "shield/safety_function.h"
#include "shield/shield_params.h"

namespace skyshield::shield {

/// The paper's shield (§IV-D, eq. 14), made sound (DESIGN §3): φ(x, u) = 1 iff for every k = 0 … N
///   (a) Z_k ⊕ footprint is disjoint from every obstacle, and
///   (b) for k ≥ 1, Z_k ⊆ Ω_j for some j ∈ {0 … N},
/// where Z_k are the forward reachable sets with the action held (ForwardReachableSetsHeldInput, paper eq. 12)
/// and Ω_j the inner recoverability sets of the target box T(x) centred at x (InnerRecoverableSets).
/// (b) is a sufficient version of the paper's R_f^u(x, N) ⊆ R_b(x, N): one j must serve all of Z_k.
///
/// Exactness: the model is split into decoupled blocks (DecoupledStateBlocks); every set is then a product
/// over blocks, so Z_k ⊆ Ω_j iff it holds in each block, decided exactly for blocks of dimension ≤ 3 and by
/// the sound Sadraddini–Tedrake LP above. When every position coordinate lies in its own block (the drone:
/// one block per axis) the position projection of Z_k is an axis-aligned box and the obstacle test is the
/// exact box–prism separating-axis test; otherwise the exact zonotope–prism test is used.
class ReachabilityShield final : public SafetyFunction {
 public:
  /// @param A_d     n×n discrete state transition matrix (invertible).
  /// @param B_d     n×m discrete input matrix.
  /// @param params  horizon, target half-widths, U, footprint, obstacles.
  /// @throws std::invalid_argument if the model is not square/compatible, non-finite or A_d is singular, or
  ///         params are invalid (ShieldParams::Validate).
  ReachabilityShield(Eigen::MatrixXd A_d, Eigen::MatrixXd B_d, ShieldParams params);

  SafetyVerdict Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                         const zonotope::Box& W) const noexcept override;

  const ShieldParams& params() const { return params_; }
  const std::vector<StateBlock>& blocks() const { return blocks_; }
  int state_dim() const { return static_cast<int>(A_d_.rows()); }
  int input_dim() const { return static_cast<int>(B_d_.cols()); }

 private:
  struct BlockModel {
    StateBlock block;
    Eigen::MatrixXd A;                          ///< A_d restricted to the block.
    Eigen::MatrixXd B;                          ///< B_d restricted to the block's states and inputs.
    zonotope::Box U{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};  ///< U restricted to the block's inputs (a dummy 1-D box if none).
    std::vector<std::pair<int, int>> positions; ///< (position axis 0..2, local index in the block).
    std::optional<InnerRecoverableSetBuilder> recoverable_sets;  ///< Ω_k of this block, precomputed part.
  };

  SafetyVerdict EvaluateUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& delta_u, const zonotope::Box& W) const;

  Eigen::MatrixXd A_d_;
  Eigen::MatrixXd B_d_;
  ShieldParams params_;
  std::vector<StateBlock> blocks_;
  std::vector<BlockModel> block_models_;
  bool positions_separable_ = false;  ///< every position coordinate in its own block.
};

}  // namespace skyshield::shield
