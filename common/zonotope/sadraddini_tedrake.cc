// Linear encodings of containment solved with GLPK.
//
// Sadraddini & Tedrake 2019, "Linear encodings for polytope containment problems", CDC, Thm. 3: for zonotopes
// X = <c_x, G_x> and Y = <c_y, G_y>, X ⊆ Y if there are Γ and β with
//   G_x = G_y Γ,   c_y − c_x = G_y β,   ‖[Γ, β]‖_∞ ≤ 1   (each row i: Σ_j |Γ_ij| + |β_i| ≤ 1).
// Absolute values are split, Γ = P − N and β = b⁺ − b⁻ with P, N, b⁺, b⁻ ≥ 0, and the feasibility LP bounds the
// row sums Σ_j (P_ij + N_ij) + b⁺_i + b⁻_i by 1 − 1e-6 (feasible iff the encoding is, up to that slack).
//
// Certifying X ⊕ tol·[−1, 1]^n ⊆ Y in floating point. From GLPK's (Γ, β) the residuals R = G_x − G_y Γ,
// r_c = (c_y − c_x) − G_y β are folded back with the pseudo-inverse G_y⁺ (G_y of full row rank, G_y G_y⁺ = I):
// Γ' = Γ + G_y⁺ R, β' = β + G_y⁺ r_c, whose residuals R', r_c' are of the order of rounding. Then for
// x = c_x + G_x ξ and b ∈ tol·[−1, 1]^n:
//   x + b = c_y + G_y (Γ' ξ − β' + G_y⁺ (b + R' ξ − r_c')) ,
// and the bracket has ∞-norm at most ρ'_i + ‖row i of G_y⁺‖_1 (tol + e'), e' = max_r (Σ_j |R'_rj| + |r_c'_r|).
// So the certificate is: max_i [ρ'_i + ‖(G_y⁺)_i‖_1 (tol + e')] ≤ 1, with ρ'_i = Σ_j |Γ'_ij| + |β'_i|.
// The rounding in forming G_y⁺ and the products is of order ε² ‖G‖ and is not tracked further.

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "zonotope/containment_internal.h"
#include "zonotope/glpk_problem.h"

namespace skyshield::zonotope::internal {
namespace {

Eigen::MatrixXd NonZeroColumns(const Eigen::MatrixXd& G) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    if (G.col(j).cwiseAbs().maxCoeff() > 0.0) keep.push_back(j);
  }
  Eigen::MatrixXd out(G.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t j = 0; j < keep.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = G.col(keep[j]);
  return out;
}

// The LP bounds the row sums by 1 − kRowSumSlack, so that a vertex solution (tight rows) still leaves room to
// absorb the margin tol and the residuals in the certificate below.
constexpr double kRowSumSlack = 1e-6;

// Singular values below this times the largest count as zero (G_y must have full row rank to certify).
constexpr double kRankTol = 1e-12;

}  // namespace

bool SadraddiniTedrakeCertifies(const Eigen::VectorXd& cx, const Eigen::MatrixXd& Gx_in, const Eigen::VectorXd& cy,
                                const Eigen::MatrixXd& Gy_in, double tol) {
  const int n = static_cast<int>(cx.size());
  const Eigen::MatrixXd Gx = NonZeroColumns(Gx_in);
  const Eigen::MatrixXd Gy = NonZeroColumns(Gy_in);
  const Eigen::VectorXd dc = cy - cx;
  const int kx = static_cast<int>(Gx.cols());
  const int ky = static_cast<int>(Gy.cols());
  if (ky < n) return false;  // Y is flat: nothing with a margin fits.

  // G_y⁺ from the SVD; full row rank required.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Gy, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s[n - 1] > kRankTol * s[0])) return false;
  const Eigen::MatrixXd Gy_pinv = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();

  // Column of P_ij (j < kx) or b⁺_i (j = kx); N_ij / b⁻_i is the next one; t is the last column.
  const int per_row = kx + 1;
  auto col = [per_row](int i, int j) { return 2 * (i * per_row + j); };
  // Rows: equality (r, j) for j ≤ kx (j = kx: the centre), then one row sum per i.
  auto eq_row = [per_row](int r, int j) { return r * per_row + j; };
  const int sum_row0 = n * per_row;
  const int num_cols = 2 * ky * per_row;

  GlpkProblem lp(sum_row0 + ky, num_cols);
  for (int c = 0; c < num_cols; ++c) lp.SetColLower(c, 0.0);
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < kx; ++j) lp.SetRowFixed(eq_row(r, j), Gx(r, j));
    lp.SetRowFixed(eq_row(r, kx), dc[r]);
  }
  for (int i = 0; i < ky; ++i) lp.SetRowUpper(sum_row0 + i, 1.0 - kRowSumSlack);
  for (int i = 0; i < ky; ++i) {
    for (int j = 0; j <= kx; ++j) {
      for (int r = 0; r < n; ++r) {
        const double g = Gy(r, i);
        if (g == 0.0) continue;
        lp.Add(eq_row(r, j), col(i, j), g);
        lp.Add(eq_row(r, j), col(i, j) + 1, -g);
      }
      lp.Add(sum_row0 + i, col(i, j), 1.0);
      lp.Add(sum_row0 + i, col(i, j) + 1, 1.0);
    }
  }
  if (!lp.Solve()) return false;

  // Certify (see the comment at the top).
  Eigen::MatrixXd Gamma(ky, kx);
  Eigen::VectorXd beta(ky);
  for (int i = 0; i < ky; ++i) {
    for (int j = 0; j < kx; ++j) Gamma(i, j) = lp.ColValue(col(i, j)) - lp.ColValue(col(i, j) + 1);
    beta[i] = lp.ColValue(col(i, kx)) - lp.ColValue(col(i, kx) + 1);
  }
  if (!Gamma.allFinite() || !beta.allFinite()) return false;
  Gamma += Gy_pinv * (Gx - Gy * Gamma);
  beta += Gy_pinv * (dc - Gy * beta);
  const Eigen::MatrixXd R = Gx - Gy * Gamma;
  const Eigen::VectorXd r_c = dc - Gy * beta;
  const double e = (R.cwiseAbs().rowwise().sum() + r_c.cwiseAbs()).maxCoeff();
  const Eigen::VectorXd rho = Gamma.cwiseAbs().rowwise().sum() + beta.cwiseAbs();
  const Eigen::VectorXd absorb = Gy_pinv.cwiseAbs().rowwise().sum() * (tol + e);
  return ((rho + absorb).array() <= 1.0).all();
}

bool PointInZonotopeLp(const Eigen::VectorXd& c, const Eigen::MatrixXd& G, const Eigen::VectorXd& p, double tol) {
  const int n = static_cast<int>(c.size());
  const int k = static_cast<int>(G.cols());
  const Eigen::VectorXd rhs = p - c;
  // Columns ξ_j ∈ [−1, 1], then slacks s_r = s⁺_r − s⁻_r with s± ∈ [0, tol]; rows
  // Σ_j G_rj ξ_j + s⁺_r − s⁻_r = p_r − c_r; minimising Σ (s⁺ + s⁻) keeps the slacks at 0 where possible.
  GlpkProblem lp(n, k + 2 * n);
  for (int j = 0; j < k; ++j) lp.SetColRange(j, -1.0, 1.0);
  for (int r = 0; r < n; ++r) {
    for (int side = 0; side < 2; ++side) {
      lp.SetColRange(k + 2 * r + side, 0.0, tol);
      lp.SetObjective(k + 2 * r + side, 1.0);
    }
    lp.SetRowFixed(r, rhs[r]);
    lp.Add(r, k + 2 * r, 1.0);
    lp.Add(r, k + 2 * r + 1, -1.0);
    for (int j = 0; j < k; ++j) {
      if (G(r, j) != 0.0) lp.Add(r, j, G(r, j));
    }
  }
  if (!lp.Solve()) return false;
  Eigen::VectorXd xi(k);
  for (int j = 0; j < k; ++j) xi[j] = std::clamp(lp.ColValue(j), -1.0, 1.0);
  const Eigen::VectorXd residual = (G * xi - rhs).cwiseAbs();
  // Accept rounding of the order of the data on top of tol.
  const Eigen::VectorXd noise = 1e-12 * (rhs.cwiseAbs() + G.cwiseAbs().rowwise().sum()).array();
  return (residual.array() <= tol + noise.array()).all();
}

}  // namespace skyshield::zonotope::internal
