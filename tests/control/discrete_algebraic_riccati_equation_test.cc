#include "control/discrete_algebraic_riccati_equation.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

namespace skyshield::control {
namespace {

using Eigen::MatrixXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// X − (Aᵀ X A − Aᵀ X B (R + Bᵀ X B)⁻¹ Bᵀ X A + Q)
MatrixXd Residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  const MatrixXd& X) {
  const MatrixXd BtXA = B.transpose() * X * A;
  return X - (A.transpose() * X * A -
              BtXA.transpose() * (R + B.transpose() * X * B).partialPivLu().solve(BtXA) + Q);
}

MatrixXd Gain(const MatrixXd& A, const MatrixXd& B, const MatrixXd& R, const MatrixXd& X) {
  return (R + B.transpose() * X * B).partialPivLu().solve(B.transpose() * X * A);
}

double SpectralRadius(const MatrixXd& M) {
  return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

MatrixXd RandomMatrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd M(rows, cols);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = normal(rng);
  return M;
}

void ExpectSymmetricPsd(const MatrixXd& X, const std::string& label) {
  EXPECT_LE((X - X.transpose()).norm(), 1e-14 * X.norm()) << label;
  const double lambda_min = Eigen::SelfAdjointEigenSolver<MatrixXd>(X).eigenvalues()(0);
  EXPECT_GE(lambda_min, -1e-10 * X.norm()) << label;
}

TEST(DiscreteAlgebraicRiccatiEquationTest, RandomStabilizableSystemsHaveZeroResidual) {
  std::mt19937 rng(2004);
  std::uniform_real_distribution<double> radius(0.3, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 8;
    const int m = 1 + (trial / 8) % 3;
    MatrixXd A = RandomMatrix(rng, n, n);
    A *= radius(rng) / SpectralRadius(A);        // stable and unstable A alike
    const MatrixXd B = RandomMatrix(rng, n, m);  // generic, so (A, B) is controllable
    // Q = Cᵀ C with C of rank 1..n (PSD, singular for rank < n).
    const MatrixXd C = RandomMatrix(rng, 1 + trial % n, n);
    const MatrixXd Q = C.transpose() * C;
    const MatrixXd D = RandomMatrix(rng, m, m);
    const MatrixXd R = D.transpose() * D + 0.1 * MatrixXd::Identity(m, m);
    const std::string label = "trial " + std::to_string(trial);
    const MatrixXd X = DiscreteAlgebraicRiccatiEquation(A, B, Q, R);
    EXPECT_LE(Residual(A, B, Q, R, X).norm(), 1e-9 * X.norm()) << label;
    ExpectSymmetricPsd(X, label);
    EXPECT_LT(SpectralRadius(A - B * Gain(A, B, R, X)), 1.0) << label;
  }
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ScalarEquationMatchesClosedFormRoot) {
  // x = a² x − a² b² x² / (r + b² x) + q  ⇔  b² x² + (r − a² r − q b²) x − q r = 0.
  for (double a : {-1.7, -0.5, 0.0, 0.3, 1.0, 1.2, 3.0}) {
    for (double b : {0.2, 1.0, -2.5}) {
      for (double q : {0.0, 0.1, 4.0}) {
        for (double r : {0.01, 1.0, 10.0}) {
          if (q == 0.0 && std::abs(a) >= 1.0) continue;  // (q, a) not detectable
          const double p = r - a * a * r - q * b * b;
          const double x = (-p + std::sqrt(p * p + 4.0 * b * b * q * r)) / (2.0 * b * b);
          const MatrixXd X = DiscreteAlgebraicRiccatiEquation(
              MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b), MatrixXd::Constant(1, 1, q),
              MatrixXd::Constant(1, 1, r));
          EXPECT_NEAR(X(0, 0), x, 1e-12 * std::max(1.0, x))
              << "a " << a << " b " << b << " q " << q << " r " << r;
        }
      }
    }
  }
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ZeroWeightOnAStableSystemGivesZero) {
  MatrixXd A(2, 2);
  A << 0.5, 0.2, 0.0, -0.3;
  const MatrixXd X = DiscreteAlgebraicRiccatiEquation(
      A, MatrixXd::Identity(2, 1), MatrixXd::Zero(2, 2), MatrixXd::Identity(1, 1));
  EXPECT_EQ(X, MatrixXd::Zero(2, 2));
}

TEST(DiscreteAlgebraicRiccatiEquationTest, SingularAIsSolved) {
  // A nilpotent shift (det A = 0): methods that need A⁻¹ fail here, the doubling does not.
  MatrixXd A = MatrixXd::Zero(3, 3);
  A(0, 1) = A(1, 2) = 1.0;
  MatrixXd B = MatrixXd::Zero(3, 1);
  B(2, 0) = 1.0;
  const MatrixXd Q = MatrixXd::Identity(3, 3), R = MatrixXd::Constant(1, 1, 2.0);
  const MatrixXd X = DiscreteAlgebraicRiccatiEquation(A, B, Q, R);
  EXPECT_LE(Residual(A, B, Q, R, X).norm(), 1e-12 * X.norm());
}

TEST(DiscreteAlgebraicRiccatiEquationTest, DoubleIntegratorConvergesToContinuousGain) {
  // ẍ = u, Q = I, R = 1: the continuous LQR gain is K = [1, √3] with P = [√3 1; 1 √3].
  // Discretized at dt with Q dt and R dt the discrete solution tends to it with O(dt) error.
  const MatrixXd K_continuous = (MatrixXd(1, 2) << 1.0, std::sqrt(3.0)).finished();
  const MatrixXd P_continuous =
      (MatrixXd(2, 2) << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0)).finished();
  double previous_error = std::numeric_limits<double>::infinity();
  for (double dt : {1e-2, 1e-3, 1e-4}) {
    const MatrixXd A = (MatrixXd(2, 2) << 1.0, dt, 0.0, 1.0).finished();
    const MatrixXd B = (MatrixXd(2, 1) << dt * dt / 2.0, dt).finished();
    const MatrixXd Q = MatrixXd::Identity(2, 2) * dt;
    const MatrixXd R = MatrixXd::Constant(1, 1, dt);
    const MatrixXd X = DiscreteAlgebraicRiccatiEquation(A, B, Q, R);
    const MatrixXd K = Gain(A, B, R, X);
    const double error = (K - K_continuous).cwiseAbs().maxCoeff();
    EXPECT_LE(error, 1.5 * dt) << "dt " << dt << " K " << K;
    EXPECT_LE((X - P_continuous).cwiseAbs().maxCoeff(), 1.5 * dt) << "dt " << dt;
    EXPECT_LT(error, 0.2 * previous_error) << "dt " << dt;  // first-order convergence
    previous_error = error;
  }
}

TEST(DiscreteAlgebraicRiccatiEquationTest, MatchesScipyOnStoredCases) {
  const std::string path = std::string(SKYSHIELD_CONTROL_GOLDEN_DIR) + "/dare_golden.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  const nlohmann::json golden = nlohmann::json::parse(in);
  const auto to_matrix = [](const nlohmann::json& rows) {
    MatrixXd M(rows.size(), rows.at(0).size());
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      for (Eigen::Index j = 0; j < M.cols(); ++j) M(i, j) = rows.at(i).at(j).get<double>();
    }
    return M;
  };
  ASSERT_GE(golden.at("cases").size(), 15u);
  for (const nlohmann::json& c : golden.at("cases")) {
    const std::string name = c.at("name").get<std::string>();
    const MatrixXd A = to_matrix(c.at("A")), B = to_matrix(c.at("B"));
    const MatrixXd Q = to_matrix(c.at("Q")), R = to_matrix(c.at("R"));
    const MatrixXd X_scipy = to_matrix(c.at("X")), K_scipy = to_matrix(c.at("K"));
    const MatrixXd X = DiscreteAlgebraicRiccatiEquation(A, B, Q, R);
    EXPECT_LE((X - X_scipy).norm(), 1e-9 * X_scipy.norm()) << name;
    EXPECT_LE((Gain(A, B, R, X) - K_scipy).norm(), 1e-8 * std::max(1.0, K_scipy.norm())) << name;
  }
}

// --- @throws -------------------------------------------------------------------------------------

struct Problem {
  MatrixXd A = (MatrixXd(2, 2) << 1.0, 0.1, 0.0, 1.0).finished();
  MatrixXd B = (MatrixXd(2, 1) << 0.005, 0.1).finished();
  MatrixXd Q = MatrixXd::Identity(2, 2);
  MatrixXd R = MatrixXd::Identity(1, 1);
  MatrixXd Solve() const { return DiscreteAlgebraicRiccatiEquation(A, B, Q, R); }
};

TEST(DiscreteAlgebraicRiccatiEquationTest, ValidProblemSolves) {
  EXPECT_NO_THROW(Problem{}.Solve());
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsOnDimensionMismatch) {
  Problem p;
  p.A = MatrixXd::Identity(2, 3);
  EXPECT_THROW(p.Solve(), std::invalid_argument);  // A not square
  p = Problem{};
  p.A = MatrixXd(0, 0);
  EXPECT_THROW(p.Solve(), std::invalid_argument);  // empty
  p = Problem{};
  p.B = MatrixXd::Ones(3, 1);
  EXPECT_THROW(p.Solve(), std::invalid_argument);  // B rows
  p = Problem{};
  p.B = MatrixXd(2, 0);
  EXPECT_THROW(p.Solve(), std::invalid_argument);  // no input
  p = Problem{};
  p.Q = MatrixXd::Identity(3, 3);
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  p = Problem{};
  p.R = MatrixXd::Identity(2, 2);
  EXPECT_THROW(p.Solve(), std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsOnNonFiniteEntry) {
  for (int which = 0; which < 4; ++which) {
    Problem p;
    MatrixXd* target[] = {&p.A, &p.B, &p.Q, &p.R};
    (*target[which])(0, 0) = kNaN;
    EXPECT_THROW(p.Solve(), std::invalid_argument) << which;
    (*target[which])(0, 0) = std::numeric_limits<double>::infinity();
    EXPECT_THROW(p.Solve(), std::invalid_argument) << which;
  }
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenQIsNotSymmetricPsd) {
  Problem p;
  p.Q(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  p = Problem{};
  p.Q(1, 1) = -0.01;  // indefinite
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  p = Problem{};
  p.Q << 1.0, 2.0, 2.0, 1.0;  // symmetric with eigenvalue −1
  EXPECT_THROW(p.Solve(), std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenRIsNotSymmetricPositiveDefinite) {
  Problem p;
  p.R(0, 0) = 0.0;
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  p.R(0, 0) = -1.0;
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  Problem q;
  q.B = MatrixXd::Identity(2, 2) * 0.1;
  q.R = (MatrixXd(2, 2) << 1.0, 0.3, 0.0, 1.0).finished();  // not symmetric
  EXPECT_THROW(q.Solve(), std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenNotStabilizable) {
  // An unstable mode that no input reaches: the iteration diverges.
  Problem p;
  p.A = (MatrixXd(2, 2) << 2.0, 0.0, 0.0, 0.5).finished();
  p.B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  EXPECT_THROW(p.Solve(), std::invalid_argument);
  p.B.setZero();
  EXPECT_THROW(p.Solve(), std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest,
     ThrowsWhenAnUnobservedUnimodularModeLeavesNoStabilizingSolution) {
  // a = 1, q = 0: x = 0 solves the DARE but leaves the closed loop at 1.
  EXPECT_THROW(DiscreteAlgebraicRiccatiEquation(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1),
                                                MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1)),
               std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenQDoesNotDetectAnUnstableMode) {
  // Documented limitation: q = 0, a = 2 has the stabilizing solution x = r (a² − 1) / b², but the
  // doubling from H₀ = Q = 0 stays at the non-stabilizing x = 0, which is rejected.
  EXPECT_THROW(DiscreteAlgebraicRiccatiEquation(MatrixXd::Constant(1, 1, 2.0), MatrixXd::Ones(1, 1),
                                                MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1)),
               std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenTheIterationDoesNotConverge) {
  // A = I without input: A_k = I and H_k = 2^k Q exactly, finite but never converging.
  Problem p;
  p.A = MatrixXd::Identity(2, 2);
  p.B.setZero();
  EXPECT_THROW(p.Solve(), std::invalid_argument);
}

TEST(DiscreteAlgebraicRiccatiEquationTest, ThrowsWhenAnUncontrollableModeIsOnTheUnitCircle) {
  // A rotation without input: in floating point A_k = A^(2^k) decays and H_k settles, but the
  // limit leaves ρ(A − B K) = 1 and is rejected.
  const double c = std::cos(0.3), s = std::sin(0.3);
  Problem p;
  p.A = (MatrixXd(2, 2) << c, -s, s, c).finished();
  p.B.setZero();
  EXPECT_THROW(p.Solve(), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::control
