#pragma once

// Building blocks of containment.cc shared between the library's .cc files; not part of the public API.

#include <Eigen/Dense>

#include "zonotope/containment.h"
#include "zonotope/halfspace_representation.h"

namespace skyshield::zonotope::internal {

/// The answer of the 2-D kernel, with no allocation.
struct Result2D {
  bool contained = true;
  bool has_witness = false;
  double dx = 0.0;  ///< Unit witness direction when has_witness.
  double dy = 0.0;
};

/// The 2-D facet-normal test (see IsSubset2D). Generator j of a set is at g[j * stride], g[j * stride + 1].
/// Along each unit facet normal a of outer it demands h_in(a) ≤ h_out(a) − facet_margin; along the normals of a
/// flat outer's affine hull h_in(f) ≤ h_out(f) + flat_slack. IsSubset uses facet_margin = tol, ContainsPoint
/// facet_margin = −tol; both flat_slack = tol.
Result2D Check2D(double icx, double icy, const double* ig, Eigen::Index istride, int m, double ocx, double ocy,
                 const double* og, Eigen::Index ostride, int k, double facet_margin, double flat_slack);

/// The worst violation max_d (h_in(d) − h_out(d) − allowance(d)) over the H-representation of outer, with
/// allowance −facet_margin on facets and +flat_slack on flat normals, and the direction attaining the largest
/// plain difference h_in(d) − h_out(d).
struct HalfspaceCheck {
  bool satisfied = true;
  double largest_difference = -1.0;  ///< max over the rows of h_in(d) − h_out(d).
  Eigen::VectorXd direction;          ///< The row attaining it (unit), empty if there are no rows.
};
HalfspaceCheck CheckHalfspaces(const Eigen::VectorXd& inner_center, const Eigen::MatrixXd& inner_generators,
                               const HalfspaceRepresentation& outer, double facet_margin, double flat_slack);

/// Sadraddini & Tedrake 2019, Thm. 3, solved with GLPK and re-checked: true only if
/// <cx, Gx> ⊕ tol·[−1, 1]^n ⊆ <cy, Gy> is certified (see sadraddini_tedrake.cc); false for a flat <cy, Gy>.
bool SadraddiniTedrakeCertifies(const Eigen::VectorXd& cx, const Eigen::MatrixXd& Gx, const Eigen::VectorXd& cy,
                                const Eigen::MatrixXd& Gy, double tol);

/// ∃ξ: ‖ξ‖_∞ ≤ 1, ‖c + Gξ − p‖_∞ ≤ tol, by GLPK, the solution re-checked.
bool PointInZonotopeLp(const Eigen::VectorXd& c, const Eigen::MatrixXd& G, const Eigen::VectorXd& p, double tol);

/// The largest h_in(d) − h_out(d) over cheap unit directions: ± coordinate axes, ± generators of both sets,
/// ± the centre offset.
struct DirectionSearch {
  double largest_difference = -1.0;
  Eigen::VectorXd direction;
};
DirectionSearch SearchViolatedDirection(const Eigen::VectorXd& cx, const Eigen::MatrixXd& Gx,
                                        const Eigen::VectorXd& cy, const Eigen::MatrixXd& Gy);

}  // namespace skyshield::zonotope::internal
