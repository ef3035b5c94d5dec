#pragma once

#include <Eigen/Core>

#include "polytope/h_polytope.h"

namespace skyshield::polytope {

/// A bounded convex polygon P = {x ∈ R² : n_iᵀx ≤ h_i, i = 0 … F−1} kept as its edges in counter-clockwise order
/// of their unit normals, with the vertex v_i = edge i ∩ edge i+1 (cyclically). Every row is a facet (an edge of
/// non-negative length) after each operation, so offsets are support values, h_i = h_P(n_i).
///
/// The operations of the predecessor set Pre(P) = A⁻¹((P ⊖ W) ⊕ (−B U)) (Borrelli, Bemporad & Morari,
/// "Predictive Control for Linear and Hybrid Systems", 2017, §10.2; Kerrigan 2000, ch. 2) for a box W and a box U,
/// each exact and O(F) except pruning after an erosion (O(F · removed edges)). All storage is sized at
/// construction: no operation allocates.
///
/// ### Algorithm
/// Erosion lowers every offset (P ⊖ W = {x : n_iᵀx ≤ h_i − h_W(n_i)}, Kolmanovsky & Gilbert 1998) and then
/// prunes: an edge i whose neighbours a, b (angular gap below π) meet at a point v with n_iᵀv ≤ h_i is implied by
/// them, since n_i is a non-negative combination of n_a and n_b, and is removed; this keeps the set unchanged.
/// When nothing more can be removed the list must form a valid polygon (every consecutive gap in (0, π), every
/// edge of non-negative length), or the set is reported empty (fail closed). The sum with a segment [−a, a]
/// shifts every edge by |n_iᵀa| and inserts the normal |n_{i+1}ᵀa| n_i + |n_iᵀa| n_{i+1} (⊥ a) at the two
/// vertices where n_iᵀa changes sign (the 2-D case of the Minkowski sum of polytopes, Fukuda 2004). The
/// preimage under an invertible A maps normals to Aᵀn (order reversed when det A < 0).
class ConvexPolygon {
 public:
  /// @param capacity the largest number of edges the polygon may reach (≥ 3).
  /// @param length_tol an edge may be this much shorter than zero (rounding) before the polygon counts as
  ///        ill-formed, absolute (≥ 0).
  /// @throws std::invalid_argument if capacity < 3 or length_tol is negative or not finite.
  ConvexPolygon(int capacity, double length_tol);

  /// The box c ± r. @return false (polygon left empty) unless r > 0 in both coordinates and all is finite.
  bool SetBox(const Eigen::Vector2d& c, const Eigen::Vector2d& r);

  /// P ⊖ (c ± r).
  /// @return false when the result is empty or not a well-formed polygon (then the polygon is empty).
  bool ErodeByBox(const Eigen::Vector2d& c, const Eigen::Vector2d& r);

  /// P ⊕ [−a, a]. @return false (polygon emptied) if P is empty, the capacity would be exceeded or a is not finite.
  bool AddSymmetricSegment(const Eigen::Vector2d& a);

  /// P + t.
  void Translate(const Eigen::Vector2d& t);

  /// {x : A x ∈ P} = {x : n_iᵀA x ≤ h_i}. @return false (polygon emptied) if A is not finite or singular or
  /// ill-conditioned (a mapped normal shorter than 1e-12).
  bool PreimageUnderLinearMap(const Eigen::Matrix2d& A);

  /// Computes the vertices if an operation left them stale (the sum with a segment carries them over exactly,
  /// v_i ± a, and the preimage maps them, A⁻¹v_i; only a skipped near-parallel edge makes them stale) and checks
  /// the polygon then.
  /// @return false (polygon emptied) if it is empty or not well-formed.
  bool ComputeVertices();

  bool empty() const { return size_ == 0; }
  int num_edges() const { return size_; }
  int capacity() const { return static_cast<int>(offsets_.size()); }
  Eigen::Vector2d normal(int i) const { return normals_.col(i); }
  double offset(int i) const { return offsets_(i); }
  /// The vertex between edge i and edge i+1 (mod F); valid after SetBox, ErodeByBox and ComputeVertices.
  Eigen::Vector2d vertex(int i) const { return vertices_.col(i); }

  /// The rows as an HPolytope (allocates). @throws std::invalid_argument if the polygon is empty.
  HPolytope ToHPolytope() const;

 private:
  Eigen::Vector2d Intersect(int a, int b) const;
  void RemoveEdge(int i);
  /// Removes implied edges, then computes the vertices and checks the polygon; empties it when ill-formed.
  bool Prune();
  /// Computes the vertices and checks every consecutive gap in (0, π) and every edge length ≥ −length_tol.
  bool VerticesWellFormed();
  /// VerticesWellFormed, emptying the polygon when it fails.
  bool ComputeVerticesAndCheck();
  void Clear() {
    size_ = 0;
    vertices_valid_ = false;
  }

  Eigen::Matrix2Xd normals_, vertices_, scratch_normals_, scratch_vertices_;
  Eigen::VectorXd offsets_, scratch_offsets_;
  int size_ = 0;
  bool vertices_valid_ = false;
  double length_tol_;
};

}  // namespace skyshield::polytope
