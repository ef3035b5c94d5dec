// Soundness of the forward reachable sets (paper eq. 12) and of the inner recoverability sets Ω_k
// (DESIGN §3) by sampling, on the drone model and on random coupled systems.
#include "shield/reachable_sets.h"

#include <random>
#include <stdexcept>

#include <glpk.h>
#include <gtest/gtest.h>

#include "shield_test_support.h"
#include "zonotope/containment.h"
#include "zonotope/minkowski_difference.h"

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::SymmetricW;
using testing::UniformIn;
using testing::VertexOf;
using zonotope::Box;

Eigen::MatrixXd RandomStableMatrix(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = normal(rng);
  return Eigen::MatrixXd::Identity(n, n) + 0.1 * A;  // invertible with overwhelming probability
}

Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = normal(rng);
  return M;
}

TEST(ForwardReachableSets, SampledTrajectoriesStayInsideEveryZkOnTheDrone) {
  std::mt19937 rng(7);
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  const Box W = SymmetricW(0.002, 0.02);
  const Box start(Eigen::VectorXd::Constant(6, -1.0), Eigen::VectorXd::Constant(6, 1.0));
  constexpr int kN = 10;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd x0 = UniformIn(start, rng);
    const Eigen::VectorXd du = UniformIn(U, rng);
    const auto Z = ForwardReachableSetsHeldInput(model.A_d, model.B_d, x0, du, W, kN);
    ASSERT_EQ(Z.size(), static_cast<size_t>(kN + 1));
    for (int sequence = 0; sequence < 10; ++sequence) {
      Eigen::VectorXd x = x0;
      for (int k = 1; k <= kN; ++k) {
        const Eigen::VectorXd w = sequence % 2 == 0 ? UniformIn(W, rng) : VertexOf(W, rng);
        x = model.A_d * x + model.B_d * du + w;
        ASSERT_TRUE(zonotope::ContainsPoint(Z[static_cast<size_t>(k)], x, 1e-9))
            << "trial " << trial << " step " << k << " x = " << x.transpose();
      }
    }
  }
}

TEST(ForwardReachableSets, SampledTrajectoriesStayInsideOnCoupledSystems) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::MatrixXd A = RandomStableMatrix(3, rng);
    const Eigen::MatrixXd B = RandomMatrix(3, 2, rng);
    Eigen::VectorXd lo(3), hi(3);
    lo << -0.05, -0.02, 0.0;
    hi << 0.05, 0.03, 0.01;
    const Box W(lo, hi);
    const Eigen::VectorXd x0 = RandomMatrix(3, 1, rng);
    const Eigen::VectorXd du = RandomMatrix(2, 1, rng);
    const auto Z = ForwardReachableSetsHeldInput(A, B, x0, du, W, 6);
    Eigen::VectorXd x = x0;
    for (int k = 1; k <= 6; ++k) {
      x = A * x + B * du + VertexOf(W, rng);
      ASSERT_TRUE(zonotope::ContainsPoint(Z[static_cast<size_t>(k)], x, 1e-9)) << "trial " << trial << " step " << k;
    }
  }
}

TEST(ForwardReachableSets, ZkIsExactlyTheSetOfReachableStates) {
  // Z_k's support in any direction is attained by a vertex disturbance sequence: w_j = c_W + r_W ⊙ sign(...)
  std::mt19937 rng(3);
  const auto model = DroneModel();
  const Box W = SymmetricW(0.001, 0.01);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd du = Eigen::VectorXd::Zero(3);
  const auto Z = ForwardReachableSetsHeldInput(model.A_d, model.B_d, x0, du, W, 5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd d = RandomMatrix(6, 1, rng);
    // Maximize d·x_5 = Σ_j d·A^{4−j} w_j: each w_j at the vertex sign(A^{4−j}ᵀ d) ⊙ r.
    Eigen::VectorXd x = x0;
    for (int j = 0; j < 5; ++j) {
      Eigen::MatrixXd A_pow = Eigen::MatrixXd::Identity(6, 6);
      for (int i = 0; i < 4 - j; ++i) A_pow = A_pow * model.A_d;
      const Eigen::VectorXd g = A_pow.transpose() * d;
      Eigen::VectorXd w = W.radius().cwiseProduct(g.cwiseSign());
      x = model.A_d * x + model.B_d * du + w;
    }
    EXPECT_NEAR(d.dot(x), Z[5].SupportFunction(d), 1e-12);
  }
}

// Finds open-loop inputs δu_0..δu_{k−1} ∈ U with A^k x + Σ_i A^{k−1−i} B δu_i ∈ T ⊖ D_k (T ⊖ D_k computed
// here independently: shrink T by Σ_{j<k} |A^j| r_W and shift by −Σ_{j<k} A^j c_W). An LP feasibility problem.
std::optional<std::vector<Eigen::VectorXd>> RecoveringInputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                             const Box& T, const Box& U, const Box& W,
                                                             const Eigen::VectorXd& x, int k) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  Eigen::VectorXd shrink = Eigen::VectorXd::Zero(n), shift = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd A_pow = Eigen::MatrixXd::Identity(n, n);
  std::vector<Eigen::MatrixXd> powers;
  for (int j = 0; j < k; ++j) {
    powers.push_back(A_pow);
    shrink += A_pow.cwiseAbs() * W.radius();
    shift += A_pow * W.center();
    A_pow = A_pow * A;
  }
  const Eigen::VectorXd free = A_pow * x;  // A^k x
  const Eigen::VectorXd lo = T.lower() + shrink - shift - free;
  const Eigen::VectorXd hi = T.upper() - shrink - shift - free;
  if ((lo.array() > hi.array()).any()) return std::nullopt;
  if (k == 0) {  // no inputs to choose: x itself must lie in T
    if ((lo.array() > 1e-9).any() || (hi.array() < -1e-9).any()) return std::nullopt;
    return std::vector<Eigen::VectorXd>{};
  }
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, n);
  glp_add_cols(lp, m * k);
  for (int r = 0; r < n; ++r) glp_set_row_bnds(lp, r + 1, lo(r) == hi(r) ? GLP_FX : GLP_DB, lo(r), hi(r));
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  for (int i = 0; i < k; ++i) {
    const Eigen::MatrixXd M = powers[static_cast<size_t>(k - 1 - i)] * B;
    for (int c = 0; c < m; ++c) {
      const int col = i * m + c + 1;
      glp_set_col_bnds(lp, col, U.lower()(c) == U.upper()(c) ? GLP_FX : GLP_DB, U.lower()(c), U.upper()(c));
      for (int r = 0; r < n; ++r) {
        if (M(r, c) == 0.0) continue;
        ia.push_back(r + 1);
        ja.push_back(col);
        ar.push_back(M(r, c));
      }
    }
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp options;
  glp_init_smcp(&options);
  options.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &options);
  std::optional<std::vector<Eigen::VectorXd>> inputs;
  if (glp_get_status(lp) == GLP_OPT || glp_get_status(lp) == GLP_FEAS) {
    inputs.emplace();
    for (int i = 0; i < k; ++i) {
      Eigen::VectorXd u(m);
      for (int c = 0; c < m; ++c) u(c) = glp_get_col_prim(lp, i * m + c + 1);
      inputs->push_back(u);
    }
  }
  glp_delete_prob(lp);
  return inputs;
}

void ExpectRecoverable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Box& T, const Box& U, const Box& W,
                       int N, std::mt19937& rng) {
  const auto Omega = InnerRecoverableSets(A, B, T, U, W, N);
  ASSERT_EQ(Omega.size(), static_cast<size_t>(N + 1));
  int non_empty = 0;
  for (int k = 0; k <= N; ++k) {
    const auto& omega = Omega[static_cast<size_t>(k)];
    if (!omega) continue;
    ++non_empty;
    for (int sample = 0; sample < 20; ++sample) {
      // A point of Ω_k: c + Gξ with ξ a random vertex (half the time) or interior point of the cube.
      Eigen::VectorXd xi(omega->num_generators());
      for (int i = 0; i < xi.size(); ++i) {
        xi(i) = sample % 2 == 0 ? (std::bernoulli_distribution(0.5)(rng) ? 1.0 : -1.0)
                                : std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      }
      const Eigen::VectorXd x0 = omega->center() + omega->generators() * xi;
      const auto inputs = RecoveringInputs(A, B, T, U, W, x0, k);
      ASSERT_TRUE(inputs.has_value()) << "no recovering input sequence for a point of Omega_" << k;
      Box T_loose(T.lower().array() - 1e-9, T.upper().array() + 1e-9);
      for (int sequence = 0; sequence < 8; ++sequence) {
        Eigen::VectorXd x = x0;
        for (int i = 0; i < k; ++i) {
          const Eigen::VectorXd w = sequence % 2 == 0 ? VertexOf(W, rng) : UniformIn(W, rng);
          x = A * x + B * (*inputs)[static_cast<size_t>(i)] + w;
        }
        ASSERT_TRUE(T_loose.Contains(x)) << "Omega_" << k << " point did not reach T: " << x.transpose();
      }
    }
  }
  EXPECT_GT(non_empty, 1);
}

TEST(InnerRecoverableSets, EveryPointIsSteeredIntoTUnderAllDisturbancesOnTheDrone) {
  std::mt19937 rng(5);
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  Eigen::VectorXd x(6);
  x << 0.1, 0.5, 1.0, 0.0, 0.2, 0.0;
  Eigen::VectorXd half(6);
  half << 0.075, 0.075, 0.075, 0.1, 0.1, 0.1;
  const Box T(x - half, x + half);
  ExpectRecoverable(model.A_d, model.B_d, T, U, SymmetricW(0.0005, 0.004), 10, rng);
}

TEST(InnerRecoverableSets, EveryPointIsSteeredIntoTOnCoupledSystems) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd A = RandomStableMatrix(3, rng);
    const Eigen::MatrixXd B = RandomMatrix(3, 2, rng);
    const Box T(Eigen::VectorXd::Constant(3, -1.0), Eigen::VectorXd::Constant(3, 1.0));
    const Box U(Eigen::VectorXd::Constant(2, -0.5), Eigen::VectorXd::Constant(2, 0.3));
    Eigen::VectorXd lo(3), hi(3);
    lo << -0.02, -0.01, 0.0;
    hi << 0.02, 0.03, 0.01;
    ExpectRecoverable(A, B, T, U, Box(lo, hi), 5, rng);
  }
}

TEST(InnerRecoverableSets, EqualsTheDefinitionBuiltFromSetOperations) {
  // Ω_k = A^{−k}[(T ⊖ D_k) ⊕ (−E_k)] with D_k, E_k as explicit Minkowski sums and the zonotope library's
  // box ⊖ zonotope: same support function in every direction as the precomputed builder.
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd A = RandomStableMatrix(3, rng);
    const Eigen::MatrixXd B = RandomMatrix(3, 2, rng);
    const Box T(Eigen::VectorXd::Constant(3, -1.0), Eigen::VectorXd::Constant(3, 1.5));
    const Box U(Eigen::VectorXd::Constant(2, -0.5), Eigen::VectorXd::Constant(2, 0.3));
    Eigen::VectorXd lo(3), hi(3);
    lo << -0.02, -0.01, 0.0;
    hi << 0.02, 0.03, 0.01;
    const Box W(lo, hi);
    const auto Omega = InnerRecoverableSets(A, B, T, U, W, 6);
    for (int k = 0; k <= 6; ++k) {
      zonotope::Zonotope D = zonotope::Zonotope::FromPoint(Eigen::VectorXd::Zero(3)), E = D;
      Eigen::MatrixXd A_pow = Eigen::MatrixXd::Identity(3, 3);
      for (int j = 0; j < k; ++j) {
        D = D.MinkowskiSum(zonotope::Zonotope::FromBox(W).LinearMap(A_pow));
        E = E.MinkowskiSum(zonotope::Zonotope::FromBox(U).LinearMap(A_pow * B));
        A_pow = A_pow * A;
      }
      const auto shrunk = zonotope::BoxMinusZonotope(T, D);
      ASSERT_EQ(shrunk.has_value(), Omega[static_cast<size_t>(k)].has_value()) << "k = " << k;
      if (!shrunk) continue;
      const zonotope::Zonotope expected =
          zonotope::Zonotope::FromBox(*shrunk).MinkowskiSum(E.LinearMap(-Eigen::MatrixXd::Identity(3, 3))).LinearMap(A_pow.inverse());
      for (int d = 0; d < 20; ++d) {
        const Eigen::VectorXd dir = RandomMatrix(3, 1, rng);
        EXPECT_NEAR(Omega[static_cast<size_t>(k)]->SupportFunction(dir), expected.SupportFunction(dir), 1e-9);
      }
    }
  }
}

TEST(InnerRecoverableSets, EmptyWhenTheDisturbanceOutgrowsTheTarget) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  const Box T(Eigen::VectorXd::Constant(6, -0.1), Eigen::VectorXd::Constant(6, 0.1));
  // 0.03 m/s per step: D_k's velocity radius 0.03 k exceeds 0.1 from k = 4 on.
  const auto Omega = InnerRecoverableSets(model.A_d, model.B_d, T, U, SymmetricW(0.0, 0.03), 6);
  EXPECT_TRUE(Omega[0].has_value());
  EXPECT_TRUE(Omega[3].has_value());
  EXPECT_FALSE(Omega[4].has_value());
  EXPECT_FALSE(Omega[6].has_value());
}

TEST(ReachableSetPreconditions, Throw) {
  const auto model = DroneModel();
  const Box W = SymmetricW(0.0, 0.01);
  const Box U(Eigen::VectorXd::Constant(3, -1.0), Eigen::VectorXd::Constant(3, 1.0));
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(6), du = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d, model.B_d, Eigen::VectorXd::Zero(5), du, W, 3), std::invalid_argument);
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d, model.B_d, x, Eigen::VectorXd::Zero(2), W, 3), std::invalid_argument);
  const Box W3(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d, model.B_d, x, du, W3, 3), std::invalid_argument);
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d, model.B_d, x, du, W, -1), std::invalid_argument);
  Eigen::VectorXd bad = x;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d, model.B_d, bad, du, W, 3), std::invalid_argument);
  EXPECT_THROW(ForwardReachableSetsHeldInput(model.A_d.leftCols(5), model.B_d, x, du, W, 3), std::invalid_argument);
  EXPECT_THROW(InnerRecoverableSets(Eigen::MatrixXd::Zero(6, 6), model.B_d, W, U, W, 3), std::invalid_argument);
  EXPECT_THROW(InnerRecoverableSets(model.A_d, model.B_d, W, U, W, -1), std::invalid_argument);
  EXPECT_THROW(InnerRecoverableSets(model.A_d, model.B_d, Box(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)), U, W, 3),
               std::invalid_argument);
  EXPECT_THROW(InnerRecoverableSets(model.A_d, model.B_d, W, W, W, 3), std::invalid_argument);
}

TEST(InnerRecoverableSetBuilder, BuildOneIsBuildBitForBit) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  const InnerRecoverableSetBuilder builder(model.A_d, model.B_d, U, 10);
  std::mt19937 rng(77);
  InnerRecoverableSetBuilder::SetStorage storage;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd x = UniformIn(Box(Eigen::VectorXd::Constant(6, -1.0), Eigen::VectorXd::Constant(6, 1.0)), rng);
    const Box T(x.array() - 0.05 - 0.05 * (trial % 3), x.array() + 0.1);
    const Box W = SymmetricW(0.0002 * (trial % 5), 0.002 * (1 + trial % 4));
    const auto Omega = builder.Build(T, W);
    for (int k = 0; k <= 10; ++k) {
      const bool nonempty = builder.BuildOne(k, T.center(), T.radius(), W.center(), W.radius(), storage);
      const auto& omega = Omega[static_cast<size_t>(k)];
      ASSERT_EQ(nonempty, omega.has_value()) << "trial " << trial << ", k " << k;
      if (!nonempty) continue;
      ASSERT_EQ(storage.center, omega->center()) << "trial " << trial << ", k " << k;
      ASSERT_EQ(storage.generators, omega->generators()) << "trial " << trial << ", k " << k;
    }
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(builder.BuildOne(11, zero, zero, zero, zero, storage), std::invalid_argument);
  EXPECT_THROW(builder.BuildOne(-1, zero, zero, zero, zero, storage), std::invalid_argument);
  EXPECT_THROW(builder.BuildOne(0, Eigen::VectorXd::Zero(5), zero, zero, zero, storage), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::shield
