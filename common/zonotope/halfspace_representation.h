#pragma once

#include <Eigen/Dense>

#include "zonotope/zonotope.h"

namespace skyshield::zonotope {

/// The H-representation of a zonotope Z = <c, G> ⊂ R^n whose affine hull c + span(G) has dimension r:
///   Z = {x : a_jᵀ x ≤ b_j for every j, f_iᵀ x = f_iᵀ c for every i},
/// with unit facet normals a_j ∈ span(G) and offsets b_j = h_Z(a_j), and an orthonormal basis f_i of span(G)^⊥
/// (empty when r = n). Both signs of each normal are listed; rows that are not facets (from degenerate subsets
/// of generators) may appear and do not change the set.
///
/// Algorithm (Althoff, Stursberg & Buss 2010, Thm. 2.1): in r-D coordinates of span(G), the facet normals are the
/// normals of the (r−1)-subsets of linearly independent generators: for r = 2 the rotated generators, for r = 3
/// the cross products g_i × g_j. The rank r counts singular values of G above 1e-12 times the largest; for r < n
/// the basis comes from the SVD of G, for r = n the coordinates are kept as they are.
struct HalfspaceRepresentation {
  int rank = 0;
  Eigen::MatrixXd facet_normals;  ///< n × m, unit columns a_j.
  Eigen::VectorXd facet_offsets;  ///< m: b_j = h_Z(a_j).
  Eigen::MatrixXd flat_normals;   ///< n × (n − r), orthonormal columns f_i.
  Eigen::VectorXd flat_offsets;   ///< n − r: f_iᵀ c.
};

/// @param z the zonotope.
/// @param max_candidates the largest number C(n_g', r − 1) of generator subsets to enumerate (n_g' = number of
///        pairwise non-parallel non-zero generators).
/// @throws std::invalid_argument if that number exceeds max_candidates.
HalfspaceRepresentation ComputeHalfspaceRepresentation(const Zonotope& z, double max_candidates = 1e6);

}  // namespace skyshield::zonotope
