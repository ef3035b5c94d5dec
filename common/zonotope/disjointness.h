#pragma once

#include <optional>

#include <Eigen/Dense>

#include "zonotope/box.h"
#include "zonotope/convex_prism.h"
#include "zonotope/zonotope.h"

namespace skyshield::zonotope {

/// The answer of a disjointness test A ∩ B = ∅.
struct DisjointnessResult {
  /// True only when a separating direction with a gap above tol is found.
  bool disjoint = false;
  /// When disjoint: a unit n with h_A(n) < −h_B(−n) − tol (max over A of n·x below min over B of n·x).
  std::optional<Eigen::Vector3d> separating_direction;
  /// When not disjoint and found cheaply: a point in both sets (see each function).
  std::optional<Eigen::Vector3d> common_point;
};

/// Exact disjointness of a 3-D zonotope and a convex prism by the separating axis theorem.
///
/// Z ∩ P = ∅ iff 0 ∉ P ⊕ (−Z), a full-dimensional polytope whose facet normals are among: P's face normals
/// (side normals a_k, ±e_z), Z's 2-face normals g_i × g_j, and the cross products g_i × e of Z's edges with P's
/// edges e (horizontal edges, e_z). So Z and P are disjoint iff one of these axes n has
/// h_Z(n) < −h_P(−n); this holds also for flat Z (a polygon, a segment, a point). Fails closed: a gap of at most
/// tol along the unit axis counts as touching (not disjoint). Sources: Gottschalk, Lin & Manocha 1996 (OBBTree,
/// separating axes); Guibas, Nguyen & Zhang 2003 (zonotope collision, Minkowski sums).
///
/// When not disjoint, common_point is set if Z's centre lies in P (cheap); FindCommonPoint solves for one always.
/// @param z3 a 3-D zonotope (position space, metres).
/// @param tol gap along unit axes that still counts as touching, ≥ 0.
/// @throws std::invalid_argument if z3 is not 3-D.
/// @throws std::invalid_argument if tol is negative or not finite.
DisjointnessResult AreDisjoint(const Zonotope& z3, const ConvexPrism& prism, double tol = 1e-9);

/// Exact disjointness of an axis-aligned 3-D box and a convex prism: the separating axes of the box and the
/// prism reduce to the z-axis and the 2-D separating axes of the xy-rectangle and the polygon (e_x, e_y and the
/// polygon's edge normals). Fails closed within tol as above. When not disjoint, common_point is always set
/// (a point of the xy-rectangle clipped by the polygon, at the middle of the z-overlap).
/// @throws std::invalid_argument if box3 is not 3-D.
/// @throws std::invalid_argument if tol is negative or not finite.
DisjointnessResult AreDisjoint(const Box& box3, const ConvexPrism& prism, double tol = 1e-9);

/// The box–prism test above for the box [lower, upper] given by its corners, with no allocation (the shield's
/// obstacle test at every horizon step).
/// @throws std::invalid_argument if a corner is not finite or lower_i > upper_i for some i.
/// @throws std::invalid_argument if tol is negative or not finite.
DisjointnessResult AreDisjoint(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, const ConvexPrism& prism,
                               double tol = 1e-9);
/// A point of Z ∩ P, by the LP "∃ξ: ‖ξ‖_∞ ≤ 1, c + Gξ ∈ P" (GLPK; the point is re-checked against P and Z with
/// slack tol), or std::nullopt if none is found.
/// @throws std::invalid_argument if z3 is not 3-D.
/// @throws std::invalid_argument if tol is negative or not finite.
std::optional<Eigen::Vector3d> FindCommonPoint(const Zonotope& z3, const ConvexPrism& prism, double tol = 1e-9);

}  // namespace skyshield::zonotope
