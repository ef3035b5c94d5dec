// The exact feedback recoverability sets P_j (paper eqs. 2, 11; DESIGN §3): they contain the open-loop Ω_j, a
// recovering state feedback built from them reaches T from every sampled state for every sampled disturbance,
// hand-computed cases, the union's growth, empty and degenerate cases, and every precondition.
#include "shield/feedback_recoverable_sets.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "polytope/h_polytope.h"
#include "shield/block_structure.h"
#include "shield/reachable_sets.h"
#include "shield_test_support.h"
#include "zonotope/containment.h"

namespace skyshield::shield {
namespace {

using polytope::HPolytope;
using testing::DroneModel;
using zonotope::Box;

struct Block {
  Eigen::MatrixXd A, B;
  Box U{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
};

// The drone's y axis [p_y, v_y] driven by the roll φ (paper §IV-A), at 50 Hz.
Block DroneAxisBlock() {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const std::vector<int> states = {1, 4}, inputs = {1};
  Block b;
  b.A = model.A_d(states, states);
  b.B = model.B_d(states, inputs);
  b.U = Box(p.DeviationInputLower()(inputs), p.DeviationInputUpper()(inputs));
  return b;
}

// A 3-D axis with a first-order attitude lag, [p, v, θ], commanded attitude as the input (DESIGN §3's 9-D model
// per axis), forward-Euler discretized at 50 Hz (any invertible A_d will do for the properties here).
Block LagAxisBlock() {
  constexpr double dt = 0.02, g = 9.81, tau = 0.1;
  Block b;
  b.A = Eigen::Matrix3d::Identity();
  b.A(0, 1) = dt;
  b.A(1, 2) = g * dt;
  b.A(2, 2) = 1.0 - dt / tau;
  b.B = Eigen::Vector3d(0.0, 0.0, dt / tau);
  b.U = Box(Eigen::VectorXd::Constant(1, -0.35), Eigen::VectorXd::Constant(1, 0.35));
  return b;
}

Box Centered(const Eigen::VectorXd& center, const Eigen::VectorXd& radius) { return Box(center - radius, center + radius); }

Eigen::VectorXd BoundingLower(const HPolytope& P) { return polytope::EnumerateVertices(P, 1e-12).vertices.rowwise().minCoeff(); }
Eigen::VectorXd BoundingUpper(const HPolytope& P) { return polytope::EnumerateVertices(P, 1e-12).vertices.rowwise().maxCoeff(); }

/// A set with its vertices, enumerated once.
struct Enumerated {
  explicit Enumerated(const HPolytope& set) : P(set), V(polytope::EnumerateVertices(set, 1e-12).vertices) {}
  double Support(const Eigen::VectorXd& n) const { return (n.transpose() * V).maxCoeff(); }
  HPolytope P;
  Eigen::MatrixXd V;  ///< d × vertices
};

double Support(const HPolytope& P, const Eigen::VectorXd& n) { return Enumerated(P).Support(n); }

// A point of the set: rejection sampling in its bounding box, or a vertex.
Eigen::VectorXd SampleIn(const Enumerated& e, std::mt19937& rng) {
  if (std::bernoulli_distribution(0.2)(rng)) {
    return e.V.col(std::uniform_int_distribution<Eigen::Index>(0, e.V.cols() - 1)(rng));
  }
  const Eigen::VectorXd lo = e.V.rowwise().minCoeff(), hi = e.V.rowwise().maxCoeff();
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const Eigen::VectorXd x = testing::UniformIn(Box(lo, hi), rng);
    if (e.P.Contains(x)) return x;
  }
  return e.V.col(0);
}

// The recovering feedback for one input: the interval of u ∈ U with A x + B u ⊕ W ⊆ next, i.e. for every row
// (n_iᵀB) u ≤ h_i − h_W(n_i) − n_iᵀA x. Returns NaN when it is empty.
double RecoveringInput(const Block& b, const HPolytope& next, const Box& W, const Eigen::VectorXd& x, std::mt19937& rng) {
  double lo = b.U.lower()(0), hi = b.U.upper()(0);
  const Eigen::VectorXd Ax = b.A * x;
  for (int i = 0; i < next.num_rows(); ++i) {
    const Eigen::VectorXd n = next.H.row(i).transpose();
    const double rhs = next.h(i) - n.dot(W.center()) - n.cwiseAbs().dot(W.radius()) - n.dot(Ax);
    const double coef = n.dot(b.B.col(0));
    if (std::abs(coef) < 1e-15) {
      if (rhs < 0.0) return std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (coef > 0.0) hi = std::min(hi, rhs / coef);
    else lo = std::max(lo, rhs / coef);
  }
  if (lo > hi) return std::numeric_limits<double>::quiet_NaN();
  return std::uniform_real_distribution<double>(lo, hi)(rng);  // any feasible u works; pick one at random
}

struct Case {
  const char* name;
  Block block;
  Eigen::VectorXd T_radius, W_center, W_radius;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"drone axis, small W", DroneAxisBlock(), Eigen::Vector2d(0.075, 0.1), Eigen::Vector2d::Zero(),
                   Eigen::Vector2d(0.0005, 0.005)});
  cases.push_back({"drone axis, the envelope's W", DroneAxisBlock(), Eigen::Vector2d(0.075, 0.1),
                   Eigen::Vector2d(0.0002, -0.003), Eigen::Vector2d(0.0027, 0.064)});
  cases.push_back({"lag axis", LagAxisBlock(), Eigen::Vector3d(0.075, 0.1, 0.05), Eigen::Vector3d::Zero(),
                   Eigen::Vector3d(0.0005, 0.005, 0.002)});
  return cases;
}

TEST(FeedbackRecoverableSets, ContainOpenLoopSets) {
  std::mt19937 rng(3);
  for (const Case& c : Cases()) {
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(c.T_radius.size(), 0.3, -0.2);
    const Box T = Centered(x, c.T_radius), W = Centered(c.W_center, c.W_radius);
    const auto P = FeedbackRecoverableSets(c.block.A, c.block.B, T, c.block.U, W, 10);
    const auto Omega = InnerRecoverableSets(c.block.A, c.block.B, T, c.block.U, W, 10);
    bool strictly_larger = false, open_loop_beyond_one_step = false;
    for (size_t j = 0; j < P.size(); ++j) {
      if (!Omega[j]) continue;
      open_loop_beyond_one_step |= j >= 2;
      ASSERT_TRUE(P[j].has_value()) << c.name << ": Ω_" << j << " exists, P_" << j << " does not";
      // Exact containment, up to the rounding margin taken off P_j.
      EXPECT_TRUE(P[j]->ContainsZonotope(Omega[j]->center(), Omega[j]->generators(), 1e-8)) << c.name << " j = " << j;
      for (int s = 0; s < 200; ++s) {
        Eigen::VectorXd beta(Omega[j]->generators().cols());
        for (Eigen::Index g = 0; g < beta.size(); ++g) {
          beta(g) = s % 2 ? (std::bernoulli_distribution(0.5)(rng) ? 1.0 : -1.0)
                          : std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
        }
        EXPECT_TRUE(P[j]->Contains(Omega[j]->center() + Omega[j]->generators() * beta, 1e-8)) << c.name << " j = " << j;
      }
      const Enumerated P_j(*P[j]);
      for (int probe = 0; probe < 50; ++probe) {
        Eigen::VectorXd n(T.dimension());
        for (Eigen::Index i = 0; i < n.size(); ++i) n(i) = std::normal_distribution<double>(0.0, 1.0)(rng);
        const double h_Omega = n.dot(Omega[j]->center()) + (n.transpose() * Omega[j]->generators()).cwiseAbs().sum();
        if (P_j.Support(n) > h_Omega + 1e-6) strictly_larger = true;
      }
    }
    // Ω_1 = P_1 (one step: the input is a single choice either way); from j = 2 feedback gains.
    if (open_loop_beyond_one_step) {
      EXPECT_TRUE(strictly_larger) << c.name << ": the feedback sets should be larger than the open-loop ones somewhere";
    }
  }
}

// Falsification: from sampled states of P_j, the feedback that keeps A x + B u ⊕ W inside P_{j−1} exists at
// every step and, with random disturbances (a third of them vertices of W), reaches T in exactly j steps.
TEST(FeedbackRecoverableSets, RecoveringFeedbackReachesTargetUnderRandomDisturbances) {
  std::mt19937 rng(17);
  for (const Case& c : Cases()) {
    const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(c.T_radius.size(), -0.4, 0.1);
    const Box T = Centered(x0, c.T_radius), W = Centered(c.W_center, c.W_radius);
    const auto P = FeedbackRecoverableSets(c.block.A, c.block.B, T, c.block.U, W, 10);
    int runs = 0;
    for (int j = 1; j <= 10; ++j) {
      if (!P[static_cast<size_t>(j)]) continue;
      const Enumerated P_j(*P[static_cast<size_t>(j)]);
      for (int seed = 0; seed < 60; ++seed) {
        Eigen::VectorXd x = SampleIn(P_j, rng);
        for (int step = j; step >= 1; --step) {
          const HPolytope& next = *P[static_cast<size_t>(step - 1)];
          const double u = RecoveringInput(c.block, next, W, x, rng);
          ASSERT_TRUE(std::isfinite(u)) << c.name << ": no recovering input from P_" << step << " at x = " << x.transpose();
          const Eigen::VectorXd w = seed % 3 == 0 ? testing::VertexOf(W, rng) : testing::UniformIn(W, rng);
          x = c.block.A * x + c.block.B.col(0) * u + w;
          ASSERT_TRUE(next.Contains(x, 1e-12)) << c.name << " step " << step;
        }
        EXPECT_TRUE(T.Contains(x, 1e-12)) << c.name << " j = " << j;
        ++runs;
      }
    }
    EXPECT_GT(runs, 300) << c.name;
  }
}

// Pre for x+ = a x + b u + w by hand: P_{j+1} = [−(ρ_j − r_W + b r_U)/a, +(…)/a] for P_j = [−ρ_j, ρ_j],
// empty once ρ_j < r_W.
TEST(FeedbackRecoverableSets, ScalarSystemByHand) {
  const Box U(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5));
  const Box T(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  const Box W(Eigen::VectorXd::Constant(1, -0.2), Eigen::VectorXd::Constant(1, 0.2));
  for (const double a : {1.0, 2.0, -2.0}) {
    const auto P = FeedbackRecoverableSets(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Ones(1, 1), T, U, W, 6);
    double rho = 1.0;
    for (size_t j = 0; j < P.size(); ++j) {
      if (j > 0) rho = rho < 0.2 ? -1.0 : (rho - 0.2 + 0.5) / std::abs(a);
      if (rho < 0.0) {
        EXPECT_FALSE(P[j].has_value()) << "a = " << a << " j = " << j;
        continue;
      }
      ASSERT_TRUE(P[j].has_value()) << "a = " << a << " j = " << j;
      EXPECT_NEAR(BoundingUpper(*P[j])(0), rho, 1e-8) << "a = " << a << " j = " << j;
      EXPECT_NEAR(BoundingLower(*P[j])(0), -rho, 1e-8) << "a = " << a << " j = " << j;
    }
  }
  // A translated target and a biased disturbance: P_j = S_j + a^{−j} c_T − Σ_{i≤j} a^{−i} c_W.
  const Box T2(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 4.0));
  const Box W2(Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 0.4));
  const auto P2 = FeedbackRecoverableSets(Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Ones(1, 1), T2, U, W2, 1);
  ASSERT_TRUE(P2[1].has_value());
  // A x + u + w ∈ [2, 4] for all w ∈ [0, 0.4], some u ∈ [−0.5, 0.5]: 2x ∈ [1.5, 4.1].
  EXPECT_NEAR(BoundingLower(*P2[1])(0), 0.75, 1e-8);
  EXPECT_NEAR(BoundingUpper(*P2[1])(0), 2.05, 1e-8);
}

// The double integrator x+ = [1 1; 0 1] x + [0; 1] u + w with T = [−1, 1]², U = [−1, 1], W = ±0.1:
// P_1 = A⁻¹([−0.9, 0.9] × [−1.9, 1.9]) = {|x₁ + x₂| ≤ 0.9, |x₂| ≤ 1.9}.
TEST(FeedbackRecoverableSets, DoubleIntegratorByHand) {
  Eigen::Matrix2d A;
  A << 1.0, 1.0, 0.0, 1.0;
  const Eigen::Vector2d B(0.0, 1.0);
  const Box T(Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(1.0, 1.0));
  const Box U(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  const Box W(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.1, 0.1));
  for (const PreSetAlgorithm algorithm : {PreSetAlgorithm::kSortedPolygon, PreSetAlgorithm::kFacetClipping}) {
    const auto P = FeedbackRecoverableSetBuilder(A, B, U, 2, algorithm).Build(T, W);
    ASSERT_TRUE(P[1].has_value());
    const Eigen::Vector2d diagonal = Eigen::Vector2d(1.0, 1.0).normalized();
    EXPECT_NEAR(Support(*P[1], diagonal), 0.9 / std::sqrt(2.0), 1e-8);
    EXPECT_NEAR(Support(*P[1], -diagonal), 0.9 / std::sqrt(2.0), 1e-8);
    EXPECT_NEAR(Support(*P[1], Eigen::Vector2d(0.0, 1.0)), 1.9, 1e-8);
    EXPECT_NEAR(Support(*P[1], Eigen::Vector2d(1.0, 0.0)), 2.8, 1e-8);
    EXPECT_TRUE(P[1]->Contains(Eigen::Vector2d(-2.8, 1.9), 1e-8));
    EXPECT_FALSE(P[1]->Contains(Eigen::Vector2d(-2.8, 1.95)));
    EXPECT_FALSE(P[1]->Contains(Eigen::Vector2d(0.5, 0.5)));
    EXPECT_EQ(P[1]->num_rows(), 4);
  }
}

TEST(FeedbackRecoverableSets, SortedPolygonAgreesWithFacetClippingOnTheDrone) {
  std::mt19937 rng(5);
  const Block b = DroneAxisBlock();
  for (const double w_v : {0.001, 0.01, 0.03, 0.064, 0.09}) {
    const Box T = Centered(Eigen::Vector2d(0.4, -0.1), Eigen::Vector2d(0.075, 0.1));
    const Box W = Centered(Eigen::Vector2d(0.0001, 0.002), Eigen::Vector2d(0.0027, w_v));
    const auto fast = FeedbackRecoverableSetBuilder(b.A, b.B, b.U, 10, PreSetAlgorithm::kSortedPolygon).Build(T, W);
    const auto ref = FeedbackRecoverableSetBuilder(b.A, b.B, b.U, 10, PreSetAlgorithm::kFacetClipping).Build(T, W);
    for (size_t j = 0; j < fast.size(); ++j) {
      ASSERT_EQ(fast[j].has_value(), ref[j].has_value()) << "W_v = " << w_v << " j = " << j;
      if (!fast[j]) continue;
      for (int probe = 0; probe < 40; ++probe) {
        const Eigen::Vector2d n = Eigen::Vector2d(std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng)).normalized();
        EXPECT_NEAR(Support(*fast[j], n), Support(*ref[j], n), 1e-9) << "W_v = " << w_v << " j = " << j;
      }
    }
  }
}

// P_j ⊆ P_{j+1} need not hold (with W larger than what U can undo, P_1 ⊂ T strictly); what holds is that the
// sets of a longer horizon start with those of the shorter one, so R_b = ∪_{j≤N} P_j grows with N.
TEST(FeedbackRecoverableSets, UnionGrowsWithTheHorizonWhileSetsNeedNotBeNested) {
  const Block b = DroneAxisBlock();
  const Box T = Centered(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.075, 0.1));
  const Box W = Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0027, 0.03));
  const auto short_horizon = FeedbackRecoverableSets(b.A, b.B, T, b.U, W, 4);
  const auto long_horizon = FeedbackRecoverableSets(b.A, b.B, T, b.U, W, 8);
  for (size_t j = 0; j < short_horizon.size(); ++j) {
    ASSERT_EQ(short_horizon[j].has_value(), long_horizon[j].has_value());
    if (!short_horizon[j]) continue;
    EXPECT_EQ(short_horizon[j]->H, long_horizon[j]->H);
    EXPECT_EQ(short_horizon[j]->h, long_horizon[j]->h);
  }
  // Not nested: the corner of T with p and v at their upper ends is in P_0 and outside P_1.
  ASSERT_TRUE(long_horizon[1].has_value());
  const Eigen::Vector2d corner(0.075, 0.1);
  EXPECT_TRUE(long_horizon[0]->Contains(corner));
  EXPECT_FALSE(long_horizon[1]->Contains(corner));
}

TEST(FeedbackRecoverableSets, EmptyAndDegenerateCases) {
  const Block b = DroneAxisBlock();
  const Box T = Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.075, 0.1));
  // T ⊖ W empty: only P_0 = T.
  const auto too_big = FeedbackRecoverableSets(b.A, b.B, T, b.U, Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.001, 0.11)), 5);
  ASSERT_TRUE(too_big[0].has_value());
  for (size_t j = 1; j < too_big.size(); ++j) EXPECT_FALSE(too_big[j].has_value()) << j;
  // A flat target (zero velocity half-width): only P_0, in both algorithms and for a 3-D block.
  const Box flat = Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.075, 0.0));
  const Box W = Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, 0.0));
  for (const PreSetAlgorithm algorithm : {PreSetAlgorithm::kSortedPolygon, PreSetAlgorithm::kFacetClipping}) {
    const auto P = FeedbackRecoverableSetBuilder(b.A, b.B, b.U, 3, algorithm).Build(flat, W);
    ASSERT_TRUE(P[0].has_value());
    EXPECT_TRUE(P[0]->Contains(Eigen::Vector2d(0.07, 0.0)));
    for (size_t j = 1; j < P.size(); ++j) EXPECT_FALSE(P[j].has_value()) << j;
  }
  const Block lag = LagAxisBlock();
  const auto P3 = FeedbackRecoverableSets(lag.A, lag.B, Centered(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.1, 0.0)),
                                          lag.U, Centered(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), 3);
  for (size_t j = 1; j < P3.size(); ++j) EXPECT_FALSE(P3[j].has_value()) << j;
  // No input (U a point): Pre only shrinks by W and maps; still exact and non-empty for a small W.
  const Box U0(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  const auto no_input = FeedbackRecoverableSets(b.A, b.B, T, U0, Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.001, 0.001)), 3);
  ASSERT_TRUE(no_input[3].has_value());
  EXPECT_TRUE(no_input[3]->Contains(Eigen::Vector2d::Zero()));
}

TEST(FeedbackRecoverableSets, ShapesAreReusedForTheSameHalfWidths) {
  const Block b = DroneAxisBlock();
  const FeedbackRecoverableSetBuilder builder(b.A, b.B, b.U, 10);
  EXPECT_EQ(builder.algorithm(), PreSetAlgorithm::kSortedPolygon);
  EXPECT_EQ(builder.capacity(), 24);
  auto shapes = builder.AllocateShapes();
  builder.BuildShapes(Eigen::Vector2d(0.075, 0.1), Eigen::Vector2d(0.001, 0.01), shapes);
  ASSERT_TRUE(shapes.built);
  shapes.offsets[3](0) += 1.0;  // a mark: not rebuilt for the same half-widths
  builder.BuildShapes(Eigen::Vector2d(0.075, 0.1), Eigen::Vector2d(0.001, 0.01), shapes);
  const double marked = shapes.offsets[3](0);
  builder.BuildShapes(Eigen::Vector2d(0.075, 0.1), Eigen::Vector2d(0.001, 0.02), shapes);
  builder.BuildShapes(Eigen::Vector2d(0.075, 0.1), Eigen::Vector2d(0.001, 0.01), shapes);
  EXPECT_NEAR(shapes.offsets[3](0), marked - 1.0, 1e-15);
  EXPECT_EQ(FeedbackRecoverableSetBuilder(LagAxisBlock().A, LagAxisBlock().B, LagAxisBlock().U, 2).algorithm(),
            PreSetAlgorithm::kFacetClipping);
}

TEST(FeedbackRecoverableSets, Throws) {
  const Block b = DroneAxisBlock();
  const Box U = b.U;
  EXPECT_THROW(FeedbackRecoverableSetBuilder(Eigen::MatrixXd::Identity(2, 3), b.B, U, 3), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(b.A, Eigen::MatrixXd::Ones(3, 1), U, 3), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Ones(4, 1), U, 3),
               std::invalid_argument);
  Eigen::MatrixXd nan_A = b.A;
  nan_A(0, 0) = NAN;
  EXPECT_THROW(FeedbackRecoverableSetBuilder(nan_A, b.B, U, 3), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(b.A, b.B, Box(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()), 3),
               std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(b.A, b.B, U, -1), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(Eigen::Matrix2d::Zero(), b.B, U, 3), std::invalid_argument);
  Eigen::Matrix2d ill = Eigen::Matrix2d::Identity();
  ill(1, 1) = 1e-10;
  EXPECT_THROW(FeedbackRecoverableSetBuilder(ill, b.B, U, 3), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSetBuilder(LagAxisBlock().A, LagAxisBlock().B, U, 3, PreSetAlgorithm::kSortedPolygon),
               std::invalid_argument);

  const FeedbackRecoverableSetBuilder builder(b.A, b.B, U, 3);
  const Box T2 = Centered(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.1, 0.1));
  const Box T3 = Centered(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_THROW(builder.Build(T3, T2), std::invalid_argument);
  EXPECT_THROW(builder.Build(T2, T3), std::invalid_argument);
  auto shapes = builder.AllocateShapes();
  EXPECT_THROW(builder.BuildShapes(Eigen::Vector3d::Ones(), Eigen::Vector2d::Ones(), shapes), std::invalid_argument);
  EXPECT_THROW(builder.BuildShapes(Eigen::Vector2d::Ones(), Eigen::Vector2d(-1.0, 0.0), shapes), std::invalid_argument);
  EXPECT_THROW(builder.BuildShapes(Eigen::Vector2d(NAN, 1.0), Eigen::Vector2d::Ones(), shapes), std::invalid_argument);
  auto foreign = FeedbackRecoverableSetBuilder(b.A, b.B, U, 5).AllocateShapes();
  EXPECT_THROW(builder.BuildShapes(Eigen::Vector2d::Ones(), Eigen::Vector2d::Zero(), foreign), std::invalid_argument);
  Eigen::VectorXd t(2);
  EXPECT_THROW(builder.Translation(4, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), t), std::invalid_argument);
  EXPECT_THROW(builder.Translation(-1, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), t), std::invalid_argument);
  EXPECT_THROW(builder.Translation(1, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), t), std::invalid_argument);
  EXPECT_THROW(builder.Translation(1, Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero(), t), std::invalid_argument);
  EXPECT_THROW(FeedbackRecoverableSets(b.A, b.B, T3, U, T2, 3), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::shield
