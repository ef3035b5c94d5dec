#include "control/linear_quadratic_regulator.h"

#include <Eigen/Cholesky>

#include "control/discrete_algebraic_riccati_equation.h"

namespace skyshield::control {

LqrResult DiscreteTimeLinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                               const Eigen::Ref<const Eigen::MatrixXd>& R) {
  LqrResult result;
  result.S = DiscreteAlgebraicRiccatiEquation(A, B, Q, R);  // validates every argument
  // K = (R + Bᵀ S B)⁻¹ Bᵀ S A; R + Bᵀ S B is symmetric PD since R ≻ 0 and S ⪰ 0.
  const Eigen::MatrixXd BtS = B.transpose() * result.S;
  const Eigen::MatrixXd R_plus_BtSB = 0.5 * (R + R.transpose()) + BtS * B;
  result.K =
      Eigen::LLT<Eigen::MatrixXd>(0.5 * (R_plus_BtSB + R_plus_BtSB.transpose())).solve(BtS * A);
  return result;
}

}  // namespace skyshield::control
