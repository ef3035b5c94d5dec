#include "control/discrete_algebraic_riccati_equation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "control/matrix_checks.h"

// Structure-preserving doubling algorithm: Chu, Fan, Lin & Wang (2004), Int. J. Control 77(8),
// 767–788; convergence (quadratic for a stabilizing solution with no unimodular eigenvalue of
// the symplectic pencil, linear in the critical case): Lin & Xu (2006), SIAM J. Matrix Anal.
// Appl. 28(1), 26–39.

#include "util/shape_text.h"

namespace skyshield::control {
namespace {

constexpr int kMaxDoublings = 100;
// Stop when a doubling changes H by at most this (relative): H_k → X quadratically, and once A_k
// has vanished a doubling leaves H unchanged to the last bit.
constexpr double kConvergenceTolerance = 1e-14;
// Acceptance of the limit.
constexpr double kResidualTolerance = 1e-8;
constexpr double kStabilityMargin = 1e-10;

constexpr const char* kName = "DiscreteAlgebraicRiccatiEquation";

std::string Arg(const char* name) { return std::string(kName) + ": " + name; }

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

Eigen::MatrixXd Symmetrized(const Eigen::MatrixXd& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

Eigen::MatrixXd DiscreteAlgebraicRiccatiEquation(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  if (n == 0 || A.cols() != n) {
    throw std::invalid_argument(Arg("A must be square and non-empty, got ") + util::ShapeText(A));
  }
  if (m == 0 || B.rows() != n) {
    throw std::invalid_argument(Arg("B must be ") + std::to_string(n) + " x m with m >= 1, got " +
                                util::ShapeText(B));
  }
  RequireShape(Q, n, n, Arg("Q"));
  RequireShape(R, m, m, Arg("R"));
  RequireFinite(A, Arg("A"));
  RequireFinite(B, Arg("B"));
  RequireFinite(Q, Arg("Q"));
  RequireFinite(R, Arg("R"));
  RequireSymmetricPositiveSemidefinite(Q, Arg("Q"));
  RequireSymmetricPositiveDefinite(R, Arg("R"));

  const Eigen::MatrixXd R_sym = Symmetrized(R);
  const Eigen::LLT<Eigen::MatrixXd> R_llt(R_sym);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // A₀ = A, G₀ = B R⁻¹ Bᵀ, H₀ = Q.
  Eigen::MatrixXd A_k = A;
  Eigen::MatrixXd G_k = Symmetrized(B * R_llt.solve(B.transpose()));
  Eigen::MatrixXd H_k = Symmetrized(Q);
  bool converged = false;
  int doublings = 0;
  for (; doublings < kMaxDoublings && !converged; ++doublings) {
    // W_k = I + G_k H_k
    const Eigen::PartialPivLU<Eigen::MatrixXd> W_k(I + G_k * H_k);
    const Eigen::MatrixXd W_k_inv_A_k = W_k.solve(A_k);  // W_k⁻¹ A_k
    const Eigen::MatrixXd W_k_inv_G_k = W_k.solve(G_k);  // W_k⁻¹ G_k
    // G_{k+1} = G_k + A_k W_k⁻¹ G_k A_kᵀ
    Eigen::MatrixXd G_next = Symmetrized(G_k + A_k * W_k_inv_G_k * A_k.transpose());
    // H_{k+1} = H_k + A_kᵀ H_k W_k⁻¹ A_k
    Eigen::MatrixXd H_next = Symmetrized(H_k + A_k.transpose() * H_k * W_k_inv_A_k);
    // A_{k+1} = A_k W_k⁻¹ A_k
    Eigen::MatrixXd A_next = A_k * W_k_inv_A_k;
    if (!H_next.allFinite() || !G_next.allFinite() || !A_next.allFinite()) {
      throw std::invalid_argument(std::string(kName) + ": the doubling iteration diverged after " +
                                  std::to_string(doublings + 1) +
                                  " doublings: no stabilizing solution ((A, B) not stabilizable?)");
    }
    // Max-entry norms: a Frobenius norm of entries near the overflow limit would itself overflow.
    const double change = (H_next - H_k).lpNorm<Eigen::Infinity>();
    converged =
        std::isfinite(change) && change <= kConvergenceTolerance * H_next.lpNorm<Eigen::Infinity>();
    A_k = std::move(A_next);
    G_k = std::move(G_next);
    H_k = std::move(H_next);
  }
  if (!converged) {
    throw std::invalid_argument(std::string(kName) + ": no convergence within " +
                                std::to_string(kMaxDoublings) +
                                " doublings: no stabilizing solution (unimodular eigenvalues?)");
  }
  const Eigen::MatrixXd& X = H_k;

  // Accept only a stabilizing solution: K = (R + Bᵀ X B)⁻¹ Bᵀ X A, ρ(A − B K) < 1.
  const Eigen::MatrixXd BtX = B.transpose() * X;
  const Eigen::LLT<Eigen::MatrixXd> S_llt(Symmetrized(R_sym + BtX * B));
  if (S_llt.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(kName) + ": R + B^T X B is not positive definite");
  }
  const Eigen::MatrixXd K = S_llt.solve(BtX * A);
  const double rho = SpectralRadius(A - B * K);
  if (!(rho < 1.0 - kStabilityMargin)) {
    throw std::invalid_argument(
        std::string(kName) + ": no stabilizing solution, the limit gives rho(A - B K) = " +
        Number(rho) + " ((A, B) not stabilizable or (Q, A) not detectable?)");
  }
  // Residual X − (Aᵀ X A − Aᵀ X B K + Q), relative to the size of its terms.
  const Eigen::MatrixXd AtXA = A.transpose() * X * A;
  const Eigen::MatrixXd correction = A.transpose() * BtX.transpose() * K;
  const double residual = (X - (AtXA - correction + Q)).norm();
  const double scale = X.norm() + AtXA.norm() + correction.norm() + Q.norm();
  if (residual > kResidualTolerance * std::max(scale, 1e-300)) {
    throw std::invalid_argument(std::string(kName) + ": no accurate solution, relative residual " +
                                Number(residual / scale) + " after " + std::to_string(doublings) +
                                " doublings");
  }
  return X;
}

}  // namespace skyshield::control
