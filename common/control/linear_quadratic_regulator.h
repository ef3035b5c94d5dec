#pragma once

#include <Eigen/Core>

namespace skyshield::control {

/// Infinite-horizon discrete LQR: the gain K and cost-to-go matrix S.
struct LqrResult {
  Eigen::MatrixXd K;  ///< m × n, the optimal input is u = −K x.
  Eigen::MatrixXd S;  ///< n × n, the cost-to-go xᵀ S x; the stabilizing DARE solution.
};

/// The discrete-time linear quadratic regulator of x_{t+1} = A x_t + B u_t minimizing
///   Σ_{t≥0} x_tᵀ Q x_t + u_tᵀ R u_t:
///   S = DiscreteAlgebraicRiccatiEquation(A, B, Q, R),  K = (R + Bᵀ S B)⁻¹ Bᵀ S A.
/// @param A n × n, @param B n × m, @param Q n × n symmetric PSD, @param R m × m symmetric PD.
/// @throws std::invalid_argument exactly as DiscreteAlgebraicRiccatiEquation (shapes, non-finite
///         entries, Q not symmetric PSD, R not symmetric PD, no stabilizing solution).
LqrResult DiscreteTimeLinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                               const Eigen::Ref<const Eigen::MatrixXd>& R);

}  // namespace skyshield::control
