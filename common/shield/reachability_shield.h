#pragma once

#include <optional>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "shield/block_structure.h"
#include "shield/feedback_recoverable_sets.h"
#include "shield/reachable_sets.h"
#include "shield/safety_function.h"
#include "shield/shield_params.h"
#include "zonotope/zonotope.h"

namespace skyshield::shield {

/// The paper's shield (§IV-D, eq. 14), made sound (DESIGN §3): φ(x, u) = 1 iff for every k = 0 … N
///   (a) Z_k ⊕ footprint is disjoint from every obstacle, and
///   (b) for k ≥ 1, Z_k ⊆ Ω_j for some j ∈ {0 … N},
/// where Z_k are the forward reachable sets with the action held (ForwardReachableSetsHeldInput, paper eq. 12)
/// and Ω_j the recoverability sets of the target box T(x) centred at x, chosen by ShieldParams::recovery_sets:
/// the open-loop sets (InnerRecoverableSets) or the paper's exact feedback sets P_j (eqs. 2, 11;
/// FeedbackRecoverableSetBuilder). (b) is a sufficient version of the paper's R_f^u(x, N) ⊆ R_b(x, N): one j
/// must serve all of Z_k.
///
/// Blocks and the one j. With box T, W, U and decoupled blocks, Pre of a product is the product of the blocks'
/// Pre, so the full system's set of index j is the product of the blocks' sets of the same j; condition (b) asks
/// for one j with Z_k's projection inside the block's set of index j in every block, i.e. Z_k ⊆ Ω_j (or P_j) of
/// the full system. Different j in different blocks would not be a proof: each block would reach its factor of
/// T at a different time, and nothing keeps a block inside its factor afterwards (T is not invariant).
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
  ///         params are invalid (ShieldParams::Validate). With kFeedback, blocks of more than
  ///         params.feedback_max_block_states states use the open-loop sets (ShieldParams).
  ReachabilityShield(Eigen::MatrixXd A_d, Eigen::MatrixXd B_d, ShieldParams params);

  /// φ(x, δu) for the per-step disturbance box W. Never throws: an exception or a non-finite intermediate
  /// value gives an unsafe verdict with reason kInternalError (fail closed).
  ///
  /// Allocation-free after the first call for the drone-like case (blocks of dimension ≤ 2, every position
  /// coordinate in its own block) when the pattern of zero-width intervals of W and T ⊖ D_k repeats (open-loop)
  /// or always (feedback, 2-D blocks; their shapes are rebuilt only when W's half-widths change): the sets
  /// live in scratch space owned by the object. Only an unsafe verdict's `detail` string is allocated. Not safe
  /// to call concurrently on one object (the scratch space is shared); use one shield per thread.
  SafetyVerdict Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                         const zonotope::Box& W) const noexcept override;

  /// Grows the footprint of the following evaluations to footprint_half_extents_m + κ σ per axis (κ =
  /// params().estimate_error_sigmas, σ the standard deviation of the position estimate's error): the proof is
  /// about the estimated state, the walls are hit by the true one (DESIGN §3). A non-finite or negative σ fails
  /// closed (an unbounded footprint: every verdict with an obstacle is unsafe). σ = 0 restores the footprint.
  void SetPositionUncertainty(const Eigen::Vector3d& position_std_m) noexcept;
  /// The footprint half extents in use, m.
  const Eigen::Vector3d& footprint_half_extents_m() const { return footprint_; }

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
    std::optional<FeedbackRecoverableSetBuilder> feedback_sets;  ///< P_j of this block (kFeedback only).
    Eigen::VectorXd target_radius;  ///< the target's half-widths h restricted to the block.
  };

  /// One block's sets for the decision under way, sized at construction and overwritten by every call.
  struct BlockScratch {
    Eigen::VectorXd x, delta_u;                   ///< the block's part of x and δu (δu = 0 if it has no input).
    Eigen::VectorXd W_lower, W_upper, W_center, W_radius;
    Eigen::VectorXd T_center, T_radius;           ///< of T(x) = [x − half-widths, x + half-widths].
    Eigen::VectorXd drift;                        ///< B δu + c(W).
    Eigen::MatrixXd W_generators;                 ///< diag of W's non-zero half-widths.
    Eigen::VectorXd mapped_center;                ///< A c(Z_k), before the drift.
    std::vector<Eigen::VectorXd> Z_center;        ///< c(Z_k), k = 0 … N.
    std::vector<Eigen::MatrixXd> Z_generators;    ///< G(Z_k), k = 0 … N.
    Eigen::VectorXd hull_radius;                  ///< interval-hull radius (scratch).
    Eigen::VectorXd Z_hull_lower, Z_hull_upper;   ///< interval hull of Z_k for the step under test.
    std::vector<char> Omega_nonempty;             ///< Ω_j exists (T ⊖ D_j non-empty), j = 0 … N.
    std::vector<InnerRecoverableSetBuilder::SetStorage> Omega;
    std::vector<Eigen::VectorXd> Omega_hull_lower, Omega_hull_upper;
    FeedbackRecoverableSetBuilder::Shapes feedback;  ///< shapes S_j of P_j (kFeedback).
    std::vector<Eigen::VectorXd> feedback_translation;  ///< t_j, P_j = S_j + t_j.
    Eigen::VectorXd shifted_center;               ///< c(Z_k) − t_j (scratch).
  };

  /// The position projection of Z_k grown by the footprint: a box when the position coordinates are
  /// separable (the drone), else a zonotope.
  struct PositionBox {
    Eigen::Vector3d lower, upper;
  };
  using PositionSet = std::variant<PositionBox, zonotope::Zonotope>;

  /// Scratch space for one block at horizon N, sized for the usual case.
  static BlockScratch AllocateScratch(const BlockModel& model, int horizon_steps);
  /// The verdict for malformed input, or std::nullopt when x, δu and W can be evaluated.
  std::optional<SafetyVerdict> RejectInvalidInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                  const Eigen::Ref<const Eigen::VectorXd>& delta_u,
                                                  const zonotope::Box& W) const;
  /// Paper eq. (12) per block: Z_0 … Z_N with the action held, into scratch_[b].
  void PropagateForwardSets(size_t b, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& delta_u, const zonotope::Box& W) const;
  /// Ω_0 … Ω_N of T(x) per block (InnerRecoverableSetBuilder) and their interval hulls, into scratch_[b].
  void BuildRecoverableSets(size_t b) const;
  /// P_0 … P_N of T(x) per block (FeedbackRecoverableSetBuilder): shapes and translations, into scratch_[b].
  void BuildFeedbackSets(size_t b) const;
  /// The position set of step k (needs PropagateForwardSets for every block).
  PositionSet PositionSetAt(int k) const;
  /// Index of the first obstacle the position set touches, or std::nullopt (DESIGN §3, condition (a)).
  std::optional<int> FirstObstacleTouched(const PositionSet& position) const;
  /// Condition (b): Z_k ⊆ Ω_j in every block for one j; tries *last_j first and stores the j that served.
  bool RecoverableAt(int k, int* last_j) const;
  /// One block, the necessary tests: Ω_j exists and its interval hull holds Z_k's (whose hull is in the scratch).
  static bool OmegaHullHolds(const BlockScratch& s, int j);
  /// … P_j exists and its bounding box holds Z_k's interval hull.
  static bool FeedbackBoxHolds(const BlockScratch& s, int j);
  /// One block, exact: Z_k ⊆ Ω_j (zonotope containment).
  static bool ContainedInOmega(const BlockScratch& s, int k, int j);
  /// One block, exact: Z_k ⊆ P_j (the facet test).
  static bool ContainedInFeedbackSet(BlockScratch& s, int k, int j);
  /// Z_k ⊆ (P_j or Ω_j) in every block, the block's own kind: the necessary tests first, then the exact ones.
  bool ContainedInRecoverySet(int k, int j) const;

  SafetyVerdict EvaluateUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& delta_u, const zonotope::Box& W) const;

  Eigen::MatrixXd A_d_;
  Eigen::MatrixXd B_d_;
  ShieldParams params_;
  Eigen::Vector3d footprint_;  ///< footprint_half_extents_m grown by SetPositionUncertainty.
  std::vector<StateBlock> blocks_;
  std::vector<BlockModel> block_models_;
  bool positions_separable_ = false;  ///< every position coordinate in its own block.
  mutable std::vector<BlockScratch> scratch_;  ///< one per block, see Evaluate.
};

}  // namespace skyshield::shield
