#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "zonotope/zonotope.h"

namespace skyshield::zonotope {

/// How IsSubset decides inner ⊆ outer.
enum class ContainmentAlgorithm {
  /// Detect the block-diagonal structure shared by both sets (DecoupledBlocks) and decide block by block:
  /// 1-D intervals, 2-D facet normals, 3-D halfspaces (all exact), blocks above 3-D by the Sadraddini–Tedrake LP
  /// (sound, sufficient). This is what the shield uses (DESIGN.md, "Exactness and speed").
  kAuto,
  /// Exact 2-D test over the facet normals of outer (requires dimension 2).
  kFacetNormals2D,
  /// Exact test against the H-representation of outer (ComputeHalfspaceRepresentation), any dimension; its cost
  /// grows as C(n_g, n − 1), meant for n ≤ 3 (and for tests above that).
  kHalfspace,
  /// Sadraddini & Tedrake 2019 linear encoding solved with GLPK: sound and sufficient, any dimension.
  kSadraddiniTedrake,
};

/// The answer of a containment test.
struct ContainmentResult {
  /// True only when inner ⊆ outer is proven with the margin tol (see IsSubset).
  bool contained = false;
  /// False only when the sufficient LP test could not show containment and no direction disproved it.
  bool exact = false;
  /// When not contained and known: a point of inner outside outer (inner's support point along the direction).
  std::optional<Eigen::VectorXd> witness_point;
  /// When not contained and known: a unit d with h_inner(d) > h_outer(d) (a proof of non-containment).
  std::optional<Eigen::VectorXd> witness_direction;
};

/// Decides inner ⊆ outer for zonotopes of the same dimension n (co-NP-hard in general; exact here in the
/// structured cases, see ContainmentAlgorithm).
///
/// Semantics of tol (a distance in the state's units): the answer fails closed. Along every unit facet normal a
/// of outer the test demands h_inner(a) ≤ h_outer(a) − tol, so "contained" means inner enlarged by a ball of
/// radius tol is still inside outer, and a set touching outer's boundary is "not contained". Only where outer is
/// flat (its affine hull has dimension < n: parallel generators, a point) inner is accepted within tol of that
/// hull, h_inner(f) ≤ h_outer(f) + tol along its normals f, since nothing could be contained otherwise. The LP
/// path certifies the margin with a box, inner ⊕ tol·[−1, 1]^n ⊆ outer (stricter), re-checking GLPK's solution
/// in double precision, and certifies nothing for a flat outer.
///
/// Exactness: the 1-D, 2-D and halfspace decisions are exact up to tol (exact = true). The LP test is sufficient:
/// when it fails, directions (coordinate axes, generators of both sets, the centre offset) are tried, and one with
/// h_inner(d) > h_outer(d) − tol makes the answer an exact "not contained"; otherwise exact = false.
///
/// Sources: 2-D facet normals and H-representation of zonotopes (Althoff, Stursberg & Buss 2010, "Computing
/// reachable sets of hybrid systems using a combination of zonotopes and polytopes", Thm. 2.1); Sadraddini &
/// Tedrake 2019, "Linear encodings for polytope containment problems", CDC, Thm. 3 (zonotope in zonotope).
///
/// @param inner the set that should be inside, dimension n.
/// @param outer the enclosing set, dimension n.
/// @param algorithm see ContainmentAlgorithm.
/// @param tol the margin, ≥ 0 and finite.
/// @throws std::invalid_argument if the dimensions differ.
/// @throws std::invalid_argument if tol is negative or not finite.
/// @throws std::invalid_argument if algorithm is kFacetNormals2D and n != 2.
/// @throws std::invalid_argument if algorithm is kHalfspace and outer has too many candidate facets
///         (ComputeHalfspaceRepresentation).
ContainmentResult IsSubset(const Zonotope& inner, const Zonotope& outer,
                           ContainmentAlgorithm algorithm = ContainmentAlgorithm::kAuto, double tol = 1e-9);

/// The exact 2-D test of IsSubset (kFacetNormals2D) on raw data, for a caller that already knows the blocks.
/// Z ⊆ Ω iff for each facet normal a of Ω (normal to each non-zero generator of Ω, both signs)
/// h_Z(a) ≤ h_Ω(a); with the margin tol as in IsSubset. An outer set whose generators are all parallel (a
/// segment, |sin| of every angle ≤ 1e-12) or all zero (a point) is handled as a flat set. Allocates only for a
/// witness. Non-finite input gives "not contained" (exact = false), no exception.
/// @param inner_center 2-vector; inner_generators 2 × m.
/// @param outer_center 2-vector; outer_generators 2 × k.
/// @param tol the margin, ≥ 0 and finite.
/// @throws std::invalid_argument if tol is negative or not finite.
ContainmentResult IsSubset2D(const Eigen::Ref<const Eigen::Vector2d>& inner_center,
                             const Eigen::Ref<const Eigen::Matrix2Xd>& inner_generators,
                             const Eigen::Ref<const Eigen::Vector2d>& outer_center,
                             const Eigen::Ref<const Eigen::Matrix2Xd>& outer_generators, double tol = 1e-9);

/// The decision of IsSubset2D alone, IsSubset2D(...).contained, for a caller that needs no witness (the shield
/// asks it ~100 times per decision). Never allocates.
/// @throws std::invalid_argument if tol is negative or not finite.
bool IsSubset2DContained(const Eigen::Ref<const Eigen::Vector2d>& inner_center,
                         const Eigen::Ref<const Eigen::Matrix2Xd>& inner_generators,
                         const Eigen::Ref<const Eigen::Vector2d>& outer_center,
                         const Eigen::Ref<const Eigen::Matrix2Xd>& outer_generators, double tol = 1e-9);

/// The finest partition of the coordinates {0, …, n−1} into blocks such that every generator of a and of b has
/// non-zero entries (|entry| > tol) in one block only. Then a = ×_blocks a[block] and b likewise (a product of
/// its projections), and a ⊆ b iff a[block] ⊆ b[block] for every block. Coordinates touched by no generator
/// are blocks of their own. Blocks are sorted, and ordered by their smallest coordinate.
/// @param tol entries with |g_ij| ≤ tol count as zero; keep 0 for an exact product structure.
/// @throws std::invalid_argument if the dimensions differ or tol is negative or not finite.
std::vector<std::vector<int>> DecoupledBlocks(const Zonotope& a, const Zonotope& b, double tol = 0.0);

/// Decides p ∈ z, accepting points within tol of z (lenient, unlike IsSubset): 1-D by the interval, 2-D and
/// 3-D by the H-representation (a·p ≤ h_z(a) + tol for every unit facet normal a), above 3-D by the LP
/// "∃ξ: ‖ξ‖_∞ ≤ 1, ‖c + Gξ − p‖_∞ ≤ tol" (GLPK, with its solution re-checked). Exact up to tol.
/// For a fail-closed membership test use IsSubset(Zonotope::FromPoint(p), z).
/// @param p point, size n.
/// @param tol ≥ 0 and finite.
/// @throws std::invalid_argument if p has not size n, is not finite, or tol is negative or not finite.
bool ContainsPoint(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& p, double tol = 1e-9);

}  // namespace skyshield::zonotope
