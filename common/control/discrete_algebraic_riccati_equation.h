#pragma once

#include <Eigen/Core>

namespace skyshield::control {

/// The stabilizing solution X of the discrete algebraic Riccati equation (DARE)
///   X = Aᵀ X A − Aᵀ X B (R + Bᵀ X B)⁻¹ Bᵀ X A + Q,
/// the one for which A − B K, K = (R + Bᵀ X B)⁻¹ Bᵀ X A, has every eigenvalue inside the unit
/// circle. For (A, B) stabilizable and (Q, A) detectable it exists and is the unique symmetric
/// positive semidefinite solution; this function requires both. (A stabilizing solution also exists
/// when an undetectable mode is strictly outside the unit circle, e.g. Q = 0 with A unstable; the
/// doubling below then converges to a non-stabilizing solution, and this function throws.)
///
/// ### Algorithm
/// The structure-preserving doubling algorithm (SDA) of Chu, Fan, Lin & Wang (2004),
/// "Structure-preserving algorithms for periodic discrete-time algebraic Riccati equations",
/// Int. J. Control 77(8), 767–788. With G = B R⁻¹ Bᵀ the DARE reads X = Aᵀ X (I + G X)⁻¹ A + Q
/// and, from A₀ = A, G₀ = G, H₀ = Q,
///   W_k = I + G_k H_k,  A_{k+1} = A_k W_k⁻¹ A_k,  G_{k+1} = G_k + A_k W_k⁻¹ G_k A_kᵀ,
///   H_{k+1} = H_k + A_kᵀ H_k W_k⁻¹ A_k,
/// where H_k is the Riccati value of a 2^k-step horizon, so H_k → X quadratically (Lin & Xu 2006,
/// SIAM J. Matrix Anal. Appl. 28(1), 26–39). It needs no inverse of A (unlike the symplectic-matrix
/// Schur methods) and only n × n solves with I + G_k H_k, which is invertible for G_k, H_k ⪰ 0.
/// The result is then checked: finite, residual ≤ 1e-8 relative, and A − B K Schur stable.
///
/// @param A n × n state matrix (n ≥ 1).
/// @param B n × m input matrix (m ≥ 1).
/// @param Q n × n state weight, symmetric positive semidefinite.
/// @param R m × m input weight, symmetric positive definite.
/// @return X, n × n, symmetric positive semidefinite.
/// @throws std::invalid_argument if A is empty or not square, or B, Q or R has the wrong shape.
/// @throws std::invalid_argument if A, B, Q or R has a non-finite entry.
/// @throws std::invalid_argument if Q is not symmetric positive semidefinite.
/// @throws std::invalid_argument if R is not symmetric positive definite.
/// @throws std::invalid_argument if no stabilizing solution is found: the iteration diverges or
///         does not converge within 100 doublings, or its limit is not stabilizing
///         (ρ(A − B K) ≥ 1 − 1e-10) or not accurate (relative residual > 1e-8). This is the case
///         when (A, B) is not stabilizable or (Q, A) is not detectable.
Eigen::MatrixXd DiscreteAlgebraicRiccatiEquation(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& R);

}  // namespace skyshield::control
