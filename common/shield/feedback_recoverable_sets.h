#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "polytope/convex_polygon.h"
#include "polytope/h_polytope.h"
#include "zonotope/box.h"

namespace skyshield::shield {

/// How the exact predecessor sets of FeedbackRecoverableSetBuilder are computed.
enum class PreSetAlgorithm {
  kAuto,           ///< kSortedPolygon for 2-D blocks, kFacetClipping for 1-D and 3-D.
  kSortedPolygon,  ///< polytope::ConvexPolygon: edges in angular order, O(F) per operation, allocation-free; 2-D only.
  kFacetClipping,  ///< polytope::HPolytope with EnumerateVertices after every step; 1-D, 2-D and 3-D.
};

/// The backward reachable set of the paper with a choice of input at every step (paper eqs. 2 and 11, DESIGN §3),
/// exact, as the iterated robust predecessor (Kerrigan 2000, ch. 2; Borrelli, Bemporad & Morari 2017, §10.2):
///   P_0 = T,   P_{j+1} = Pre(P_j) = A_d⁻¹((P_j ⊖ W) ⊕ (−B_d U)),   R_b = ∪_{j ≤ N} P_j,
/// for the box target T, the per-step disturbance box W and the input box U (deviation coordinates).
///
/// Recovery (induction on j): P_0 = T. If x ∈ P_{j+1}, then A_d x ∈ (P_j ⊖ W) ⊕ (−B_d U), so some u ∈ U gives
/// A_d x + B_d u ∈ P_j ⊖ W and hence A_d x + B_d u + w ∈ P_j for every w ∈ W. A state feedback (choosing that u
/// from the state it sees) therefore reaches T in exactly j steps from every x ∈ P_j, for every disturbance
/// sequence in W. With u chosen in advance instead, one gets the open-loop sets Ω_j of InnerRecoverableSets,
/// and Ω_j ⊆ P_j for every j (the feedback may always play the open-loop sequence).
///
/// Structure used for speed. Pre is translation-equivariant, Pre(P + c) = Pre(P) + A_d⁻¹c, and with
/// W = c_W ⊕ W₀ (W₀ centred) Pre_W(P) = Pre_{W₀}(P) − A_d⁻¹c_W. So P_j = S_j + t_j with the shape S_j of the
/// centred target and disturbance, which depends only on the half-widths r_T and r_W, and the translation
///   t_j = A_d^{−j} c_T − Σ_{i=1..j} A_d^{−i} c_W.
/// BuildShapes computes S_0 … S_N (and skips the work when r_T and r_W are those of the last call); Translation
/// gives t_j.
///
/// Exactness and failing closed. Every step is exact (polytope::ConvexPolygon, polytope::HPolytope). To make
/// rounding errors unable to enlarge a set, every computed P_{j+1} is additionally eroded by the box of
/// half-widths kRoundingMargin · r_T (≈ 1e-10 m for the drone), far above the rounding error of the step:
/// so the computed P_{j+1} ⊆ Pre(computed P_j), and by monotonicity of Pre every computed set is inside the exact
/// one. An empty T ⊖ W, a flat target (a zero half-width), a set that is not a well-formed polytope, an
/// unbounded face, or more rows than the capacity make P_j and every later set empty (no proof from them).
class FeedbackRecoverableSetBuilder {
 public:
  /// Relative size of the erosion taken off every computed set against rounding (see the class comment).
  static constexpr double kRoundingMargin = 1e-9;
  /// Row capacity of a set computed with kFacetClipping.
  static constexpr int kMaxRowsFacetClipping = 512;

  /// @param A_d  n×n, invertible, n ∈ {1, 2, 3} (one block of DecoupledStateBlocks).
  /// @param B_d  n×m.
  /// @param U    input box, dimension m (deviation coordinates).
  /// @param horizon_steps N ≥ 0.
  /// @param algorithm see PreSetAlgorithm.
  /// @throws std::invalid_argument on a dimension mismatch, n outside [1, 3], a non-finite model, N < 0, A_d
  ///         singular or ill-conditioned (condition number above 1e8), or kSortedPolygon for n ≠ 2.
  FeedbackRecoverableSetBuilder(const Eigen::Ref<const Eigen::MatrixXd>& A_d, const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                const zonotope::Box& U, int horizon_steps,
                                PreSetAlgorithm algorithm = PreSetAlgorithm::kAuto);

  /// P_0 … P_N of the target T and the disturbance box W; std::nullopt for an empty (or failed-closed) set.
  /// @throws std::invalid_argument if T or W does not have dimension n.
  std::vector<std::optional<polytope::HPolytope>> Build(const zonotope::Box& T, const zonotope::Box& W) const;

  /// The shapes S_j = P_j − t_j, in storage sized once by AllocateShapes.
  struct Shapes {
    std::vector<Eigen::MatrixXd> normals;  ///< per j: capacity × n, the first num_rows[j] rows are used.
    std::vector<Eigen::VectorXd> offsets;  ///< per j: capacity.
    std::vector<int> num_rows;             ///< per j: 0 for an empty set.
    std::vector<Eigen::VectorXd> lower, upper;  ///< per j: bounding box of S_j (from its vertices).
    Eigen::VectorXd T_radius, W_radius;    ///< the half-widths the shapes were built for.
    bool built = false;
    std::optional<polytope::ConvexPolygon> polygon;  ///< workspace of kSortedPolygon.
  };
  Shapes AllocateShapes() const;

  /// S_0 … S_N for the half-widths r_T of T and r_W of W, into `out`; nothing is done when `out` already holds
  /// them for these half-widths (bitwise equal). Allocation-free with kSortedPolygon.
  /// @throws std::invalid_argument if a radius has not size n, is negative or not finite, or `out` was not made
  ///         by AllocateShapes of this builder.
  void BuildShapes(const Eigen::Ref<const Eigen::VectorXd>& T_radius, const Eigen::Ref<const Eigen::VectorXd>& W_radius,
                   Shapes& out) const;

  /// t_j = A_d^{−j} c_T − Σ_{i=1..j} A_d^{−i} c_W, so that P_j = S_j + t_j. Allocation-free when `t` has size n.
  /// @throws std::invalid_argument if j is outside [0, N] or a centre has not size n.
  void Translation(int j, const Eigen::Ref<const Eigen::VectorXd>& T_center, const Eigen::Ref<const Eigen::VectorXd>& W_center,
                   Eigen::VectorXd& t) const;

  int dimension() const { return n_; }
  int horizon_steps() const { return horizon_steps_; }
  PreSetAlgorithm algorithm() const { return algorithm_; }
  /// Rows a set may have (4 + 2 N m for kSortedPolygon, exact bound; kMaxRowsFacetClipping otherwise).
  int capacity() const { return capacity_; }

 private:
  void BuildWithPolygon(const Eigen::VectorXd& T_radius, const Eigen::VectorXd& W_radius, Shapes& out) const;
  void BuildWithFacetClipping(const Eigen::VectorXd& T_radius, const Eigen::VectorXd& W_radius, Shapes& out) const;

  int n_;
  int horizon_steps_;
  PreSetAlgorithm algorithm_;
  int capacity_;
  Eigen::MatrixXd A_;                     ///< A_d.
  std::vector<Eigen::VectorXd> segments_; ///< a_l = B_d e_l r_U,l: −B_d U = −B_d c_U ⊕ Σ_l [−a_l, a_l].
  Eigen::VectorXd input_shift_;           ///< −B_d c_U.
  std::vector<Eigen::MatrixXd> A_inv_pow_;  ///< A_d^{−j}, j = 0 … N.
  std::vector<Eigen::MatrixXd> A_inv_sum_;  ///< Σ_{i=1..j} A_d^{−i}, j = 0 … N.
};

/// FeedbackRecoverableSetBuilder(A_d, B_d, U, N).Build(T, W): P_0 … P_N for one block (n ≤ 3).
/// @throws std::invalid_argument as the builder and Build.
std::vector<std::optional<polytope::HPolytope>> FeedbackRecoverableSets(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                                        const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                                        const zonotope::Box& T, const zonotope::Box& U,
                                                                        const zonotope::Box& W, int horizon_steps);

}  // namespace skyshield::shield
