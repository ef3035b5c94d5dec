#pragma once

#include <vector>

#include <Eigen/Core>

namespace skyshield::polytope {

/// A polytope in H-representation, P = {x ∈ R^d : H x ≤ h}, d ∈ {1, 2, 3}, every row n_iᵀ of H of unit length.
/// The rows need not be irredundant. An empty row set is not allowed (P would be R^d): every set here is
/// bounded, and an empty P is represented by the caller (std::nullopt), not by inconsistent rows.
struct HPolytope {
  Eigen::MatrixXd H;  ///< F × d, unit rows.
  Eigen::VectorXd h;  ///< F offsets.

  int dimension() const { return static_cast<int>(H.cols()); }
  int num_rows() const { return static_cast<int>(H.rows()); }

  /// The box c ± r as 2d rows ±e_i.
  /// @throws std::invalid_argument if the sizes differ, are not in [1, 3], an entry is not finite, or r < 0.
  static HPolytope FromBox(const Eigen::Ref<const Eigen::VectorXd>& center, const Eigen::Ref<const Eigen::VectorXd>& radius);

  /// True iff n_iᵀ x ≤ h_i + tol for every row.
  /// @throws std::invalid_argument if x has not size d.
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& x, double tol = 0.0) const;

  /// Z = <c, G> ⊆ P, exact: iff n_iᵀ c + Σ_j |n_iᵀ g_j| ≤ h_i + tol for every row (the support function of Z in
  /// direction n_i; Z ⊆ {n_iᵀ x ≤ h_i} iff h_Z(n_i) ≤ h_i, and P is their intersection).
  /// @throws std::invalid_argument if c has not size d or G not d rows.
  bool ContainsZonotope(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& G,
                        double tol = 0.0) const;
};

/// The vertices of a bounded H-polytope and which rows each one lies on.
struct VertexEnumeration {
  bool empty = true;                       ///< no point satisfies every row (within tol).
  Eigen::MatrixXd vertices;                ///< d × V, one column per vertex found (a vertex may repeat).
  std::vector<std::vector<int>> incident;  ///< per vertex, the rows i with |n_iᵀ v − h_i| ≤ tol.
  std::vector<char> row_touches;           ///< per row: its hyperplane meets P (the face F_i = P ∩ {n_iᵀx = h_i} ≠ ∅).
};

/// Exact vertex enumeration by facet clipping (in the spirit of Fukuda's "Frequently asked questions in
/// polyhedral computation", §2.15, specialised to d ≤ 3): for every row i the face F_i is computed by clipping
/// the hyperplane n_iᵀx = h_i with every other row, as an interval on a line (d = 2) or as a polygon in the plane
/// (d = 3, the same clipping one dimension down); the end points are the vertices. O(F²) for d = 2, O(F³) for
/// d = 3. A row whose face is empty (h_i > h_P(n_i) by more than tol) touches nothing and is redundant; rows
/// within tol of P are kept as touching (fail closed: a kept redundant row never enlarges the set).
/// @param tol absolute tolerance of the comparisons (≥ 0).
/// @throws std::invalid_argument if P has no rows, a dimension outside [1, 3], non-finite entries, or is
///         unbounded along a row's hyperplane (the caller treats that as numerical doubt).
VertexEnumeration EnumerateVertices(const HPolytope& P, double tol);

/// Removes from P the rows that touch nothing (`vertices` = EnumerateVertices(P, tol), P non-empty) and renumbers
/// the enumeration's incidences to match. The offsets of the rows left are then support values, h_i = h_P(n_i)
/// within tol.
/// @throws std::invalid_argument if the enumeration is not of P.
void RemoveNonTouchingRows(HPolytope* P, VertexEnumeration* vertices);

/// P ⊖ W for the box W = c ± r, exact for any H-representation: {x : n_iᵀx ≤ h_i − h_W(n_i)} with the
/// support h_W(n) = nᵀc + |n|ᵀr (Kolmanovsky & Gilbert 1998, Thm. 2.3).
/// @throws std::invalid_argument on a dimension mismatch or r < 0.
HPolytope ErodeByBox(const HPolytope& P, const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& r);

/// P ⊕ [−a, a], exact when every row of P is tight (RemoveNonTouchingRows) and `vertices` enumerates P. The
/// facets of the sum are the facets of P, shifted by h_S(n_i) = |n_iᵀa|, and one facet per face of dimension
/// d − 2 of P on the silhouette seen along a (a pair of adjacent facets with n_iᵀa, n_kᵀa of opposite signs),
/// with the normal |n_kᵀa| n_i + |n_iᵀa| n_k ⊥ a (Fourier–Motzkin elimination of the segment parameter,
/// restricted to adjacent pairs: Fukuda 2004, "From the zonotope construction to the Minkowski addition of
/// convex polytopes", the faces of P ⊕ S are sums of faces with a common normal). Its offset is taken as the
/// support of P over the enumerated vertices, so every row is a valid supporting half-space of the sum.
/// Adjacency is read liberally (the two rows share an incident vertex): an extra row is a valid support and
/// only the cost grows; a missed pair would enlarge the set, which this choice excludes.
/// @throws std::invalid_argument on a dimension mismatch or a non-finite a.
HPolytope MinkowskiSumSymmetricSegment(const HPolytope& P, const VertexEnumeration& vertices,
                                       const Eigen::Ref<const Eigen::VectorXd>& a);

/// {A⁻¹ y : y ∈ P} = {x : H A x ≤ h}, rows rescaled to unit length.
/// @throws std::invalid_argument on a dimension mismatch, or a row n_iᵀA shorter than 1e-12 (A ill-conditioned).
HPolytope PreimageUnderLinearMap(const HPolytope& P, const Eigen::Ref<const Eigen::MatrixXd>& A);

}  // namespace skyshield::polytope
