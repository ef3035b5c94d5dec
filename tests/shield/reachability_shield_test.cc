// The shield's safety function φ(x, u) (paper eq. 14, DESIGN §3): analytic cases, monotonicity in W,
// agreement of the block-wise decision with a full-dimensional one, and fail-closed behaviour.
#include "shield/reachability_shield.h"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "shield/block_structure.h"
#include "shield/reachable_sets.h"
#include "shield_test_support.h"
#include "zonotope/containment.h"
#include "zonotope/disjointness.h"

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::DroneShieldParams;
using testing::SymmetricW;
using testing::UniformIn;
using zonotope::Box;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A wall: the slab y ∈ [y_min, y_min + 0.2], x ∈ [−1, 1], z ∈ [0, 3].
zonotope::ConvexPrism WallAtY(double y_min) {
  return zonotope::ConvexPrism({{-1.0, y_min}, {1.0, y_min}, {1.0, y_min + 0.2}, {-1.0, y_min + 0.2}}, 0.0, 3.0);
}

Eigen::VectorXd Hovering(double x, double y, double z) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(6);
  s << x, y, z, 0.0, 0.0, 0.0;
  return s;
}

// Reference φ without block splitting: full 6-D sets and the zonotope library's containment and disjointness.
bool ReferenceSafe(const dynamics::DiscreteLinearModel& model, const ShieldParams& params, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& du, const Box& W) {
  const int N = params.horizon_steps;
  const Box T(x - params.target_half_widths, x + params.target_half_widths);
  const auto Omega = InnerRecoverableSets(model.A_d, model.B_d, T, params.deviation_input_box, W, N);
  return testing::ReferenceSafeWith(model, params, x, du, W, [&](int, const zonotope::Zonotope& Zk) {
    for (int j = 0; j <= N; ++j) {
      const auto& omega = Omega[static_cast<size_t>(j)];
      if (omega && zonotope::IsSubset(Zk, *omega).contained) return true;
    }
    return false;
  });
}

TEST(ReachabilityShield, DroneDecomposesIntoThreeAxes) {
  const ReachabilityShield shield(DroneModel().A_d, DroneModel().B_d, DroneShieldParams());
  ASSERT_EQ(shield.blocks().size(), 3u);
  EXPECT_EQ(shield.blocks()[0].states, (std::vector<int>{0, 3}));
  EXPECT_EQ(shield.blocks()[0].inputs, (std::vector<int>{2}));  // x with pitch
  EXPECT_EQ(shield.blocks()[1].states, (std::vector<int>{1, 4}));
  EXPECT_EQ(shield.blocks()[1].inputs, (std::vector<int>{1}));  // y with roll
  EXPECT_EQ(shield.blocks()[2].states, (std::vector<int>{2, 5}));
  EXPECT_EQ(shield.blocks()[2].inputs, (std::vector<int>{0}));  // z with thrust
}

TEST(ReachabilityShield, HoveringAtTheGoalAwayFromWallsIsSafe) {
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(WallAtY(1.0));
  const ReachabilityShield shield(DroneModel().A_d, DroneModel().B_d, params);
  const SafetyVerdict verdict = shield.Evaluate(Hovering(0.0, 0.0, 1.0), Eigen::Vector3d::Zero(), SymmetricW(0.0005, 0.005));
  EXPECT_TRUE(verdict.safe) << verdict.detail;
  EXPECT_EQ(verdict.reason, SafetyReason::kSafe);
}

TEST(ReachabilityShield, ActionThatReachesAWallWithinTheHorizonIsUnsafeWithTheObstacleReason) {
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(WallAtY(3.0));   // far away: never hit
  params.obstacles.push_back(WallAtY(0.35));  // the one in the way
  const ReachabilityShield shield(DroneModel().A_d, DroneModel().B_d, params);
  Eigen::VectorXd x = Hovering(0.0, 0.25, 1.0);
  x(4) = 0.5;  // flying at 0.5 m/s towards the wall: 0.01 m per step, contact when y + 0.05 >= 0.35
  const SafetyVerdict verdict = shield.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.0, 0.0));
  EXPECT_FALSE(verdict.safe);
  EXPECT_EQ(verdict.reason, SafetyReason::kObstacle);
  EXPECT_EQ(verdict.obstacle_index, 1);
  EXPECT_EQ(verdict.step, 5);  // y_5 = 0.30: the footprint's edge reaches 0.35
  // Braking hard (roll φ > 0 accelerates towards −y, paper B(4,1) = −g) keeps it off the wall.
  EXPECT_TRUE(shield.Evaluate(x, Eigen::Vector3d(0.0, 0.3, 0.0), SymmetricW(0.0, 0.0)).reason != SafetyReason::kObstacle);
}

TEST(ReachabilityShield, AHeldFullTiltIsNotRecoverable) {
  const ReachabilityShield shield(DroneModel().A_d, DroneModel().B_d, DroneShieldParams());
  const dynamics::QuadrotorParams p;
  const SafetyVerdict verdict =
      shield.Evaluate(Hovering(0.0, 0.0, 1.0), Eigen::Vector3d(0.0, 0.0, p.max_tilt_rad), SymmetricW(0.0005, 0.005));
  EXPECT_FALSE(verdict.safe);
  EXPECT_EQ(verdict.reason, SafetyReason::kNotRecoverable);
  EXPECT_GE(verdict.step, 1);
}

TEST(ReachabilityShield, LargerDisturbanceBoundsMakeTheShieldStricter) {
  // Monotonicity: W1 ⊆ W2 ⇒ (safe under W2 ⇒ safe under W1).
  std::mt19937 rng(21);
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(WallAtY(0.6));
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box states(Eigen::VectorXd((Eigen::VectorXd(6) << -0.2, -0.2, 0.8, -0.3, -0.3, -0.3).finished()),
                   Eigen::VectorXd((Eigen::VectorXd(6) << 0.2, 0.4, 1.2, 0.3, 0.3, 0.3).finished()));
  const Box actions(params.deviation_input_box.lower() * 0.3, params.deviation_input_box.upper() * 0.3);
  int safe_under_large = 0, safe_under_small = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::VectorXd du = UniformIn(actions, rng);
    const Box W2 = SymmetricW(0.001, 0.008);
    const Box W1(UniformIn(Box(W2.lower(), W2.center()), rng), UniformIn(Box(W2.center(), W2.upper()), rng));
    const bool large = shield.Evaluate(x, du, W2).safe;
    const bool small = shield.Evaluate(x, du, W1).safe;
    safe_under_large += large;
    safe_under_small += small;
    if (large) {
      EXPECT_TRUE(small) << "trial " << trial;
    }
  }
  EXPECT_GT(safe_under_large, 20);               // the property is exercised
  EXPECT_GT(safe_under_small, safe_under_large);  // and smaller bounds do accept more
}

TEST(ReachabilityShield, BlockwiseDecisionEqualsTheFullDimensionalOne) {
  std::mt19937 rng(33);
  ShieldParams params = DroneShieldParams();
  params.horizon_steps = 6;
  params.obstacles.push_back(WallAtY(0.5));
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box states(Eigen::VectorXd((Eigen::VectorXd(6) << -0.1, 0.0, 0.9, -0.4, -0.4, -0.3).finished()),
                   Eigen::VectorXd((Eigen::VectorXd(6) << 0.1, 0.4, 1.1, 0.4, 0.6, 0.3).finished()));
  const Box actions(params.deviation_input_box.lower() * 0.4, params.deviation_input_box.upper() * 0.4);
  int safe = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::VectorXd du = UniformIn(actions, rng);
    const Box W = SymmetricW(0.0005, std::uniform_real_distribution<double>(0.0, 0.01)(rng));
    const bool blockwise = shield.Evaluate(x, du, W).safe;
    safe += blockwise;
    EXPECT_EQ(blockwise, ReferenceSafe(model, params, x, du, W)) << "trial " << trial;
  }
  EXPECT_GT(safe, 10);
  EXPECT_LT(safe, 140);
}

TEST(ReachabilityShield, CoupledSystemTakesTheGeneralPathAndAgreesWithTheReference) {
  // A 3-state system whose coordinates are all coupled: one 3-D block, positions not separable.
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << 1.0, 0.02, 0.01, 0.0, 1.0, 0.02, 0.01, 0.0, 1.0;
  B << 0.0, 0.0, 0.02;
  dynamics::DiscreteLinearModel model{A, B, 0.02};
  ShieldParams params;
  params.horizon_steps = 5;
  params.target_half_widths = Eigen::VectorXd::Constant(3, 0.1);
  params.deviation_input_box = Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  params.footprint_half_extents_m = Eigen::Vector3d(0.01, 0.01, 0.01);
  params.obstacles.push_back(WallAtY(0.3));
  const ReachabilityShield shield(A, B, params);
  ASSERT_EQ(shield.blocks().size(), 1u);
  std::mt19937 rng(4);
  int safe = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::VectorXd x = UniformIn(Box(Eigen::VectorXd::Constant(3, -0.1), Eigen::VectorXd::Constant(3, 0.3)), rng);
    const Eigen::VectorXd du = UniformIn(params.deviation_input_box, rng);
    const Box W(Eigen::VectorXd::Constant(3, -0.002), Eigen::VectorXd::Constant(3, 0.002));
    const bool verdict = shield.Evaluate(x, du, W).safe;
    safe += verdict;
    EXPECT_EQ(verdict, ReferenceSafe(model, params, x, du, W)) << "trial " << trial;
  }
  EXPECT_GT(safe, 0);
}

TEST(ReachabilityShield, FailsClosedOnBadInput) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, DroneShieldParams());
  const Box W = SymmetricW(0.0, 0.005);
  Eigen::VectorXd x = Hovering(0, 0, 1);
  x(3) = kNaN;
  EXPECT_EQ(shield.Evaluate(x, Eigen::Vector3d::Zero(), W).reason, SafetyReason::kInvalidInput);
  EXPECT_EQ(shield.Evaluate(Eigen::VectorXd::Zero(5), Eigen::Vector3d::Zero(), W).reason, SafetyReason::kInvalidInput);
  EXPECT_EQ(shield.Evaluate(Hovering(0, 0, 1), Eigen::Vector3d(kNaN, 0, 0), W).reason, SafetyReason::kInvalidInput);
  EXPECT_EQ(shield.Evaluate(Hovering(0, 0, 1), Eigen::VectorXd::Zero(2), W).reason, SafetyReason::kInvalidInput);
  EXPECT_EQ(shield.Evaluate(Hovering(0, 0, 1), Eigen::Vector3d::Zero(), Box(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3))).reason,
            SafetyReason::kInvalidInput);
  EXPECT_EQ(shield.Evaluate(Hovering(0, 0, 1), Eigen::Vector3d(0.0, 0.0, 0.5), W).reason, SafetyReason::kInputOutsideU);
  EXPECT_EQ(shield.Evaluate(Hovering(0, 0, 1), Eigen::Vector3d(10.0, 0.0, 0.0), W).reason, SafetyReason::kInputOutsideU);
  // An astronomically large state overflows the sets: fail closed rather than answer.
  const SafetyVerdict huge = shield.Evaluate(Hovering(1e308, 0, 1), Eigen::Vector3d::Zero(), W);
  EXPECT_FALSE(huge.safe);
}

TEST(ReachabilityShield, ConstructorPreconditionsThrow) {
  const auto model = DroneModel();
  EXPECT_THROW(ReachabilityShield(Eigen::MatrixXd::Zero(6, 6), model.B_d, DroneShieldParams()), std::invalid_argument);
  EXPECT_THROW(ReachabilityShield(model.A_d.leftCols(5), model.B_d, DroneShieldParams()), std::invalid_argument);
  EXPECT_THROW(ReachabilityShield(model.A_d, model.B_d.topRows(5), DroneShieldParams()), std::invalid_argument);
  Eigen::MatrixXd A_nan = model.A_d;
  A_nan(0, 0) = kNaN;
  EXPECT_THROW(ReachabilityShield(A_nan, model.B_d, DroneShieldParams()), std::invalid_argument);
  ShieldParams params = DroneShieldParams();
  params.horizon_steps = 0;
  EXPECT_THROW(ReachabilityShield(model.A_d, model.B_d, params), std::invalid_argument);
}

TEST(ShieldParams, ValidatePreconditionsThrow) {
  const ShieldParams good = DroneShieldParams();
  EXPECT_NO_THROW(good.Validate(6, 3));
  ShieldParams p = good;
  p.horizon_steps = 201;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p = good;
  p.target_half_widths = Eigen::VectorXd::Constant(5, 0.1);
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p = good;
  p.target_half_widths(2) = -0.1;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p = good;
  p.target_half_widths(2) = kNaN;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  EXPECT_THROW(good.Validate(6, 2), std::invalid_argument);  // U has 3 inputs
  p = good;
  p.position_indices = {0, 1, 1};
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p.position_indices = {0, 1, 6};
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p.position_indices = {0, 1};
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p = good;
  p.footprint_half_extents_m(0) = -0.01;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p = good;
  p.estimate_error_sigmas = -1.0;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
  p.estimate_error_sigmas = kNaN;
  EXPECT_THROW(p.Validate(6, 3), std::invalid_argument);
}

TEST(ReachabilityShield, ThePositionEstimateErrorGrowsTheFootprint) {
  // Hovering with the footprint's edge 2 mm from a wall (y + 0.05 = 0.348 vs the wall at 0.35), W = 0: safe with
  // an exact estimate; with σ_y = 1 mm and κ = 4 the grown footprint reaches 4 mm past the edge: unsafe.
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(WallAtY(0.35));
  params.estimate_error_sigmas = 4.0;
  ReachabilityShield shield(DroneModel().A_d, DroneModel().B_d, params);
  const Eigen::VectorXd x = Hovering(0.0, 0.298, 1.0);
  const Box W = SymmetricW(0.0, 0.0);
  EXPECT_TRUE(shield.Evaluate(x, Eigen::Vector3d::Zero(), W).safe);
  shield.SetPositionUncertainty(Eigen::Vector3d(0.0, 0.001, 0.0));
  EXPECT_EQ(shield.footprint_half_extents_m(), params.footprint_half_extents_m + Eigen::Vector3d(0.0, 0.004, 0.0));
  SafetyVerdict verdict = shield.Evaluate(x, Eigen::Vector3d::Zero(), W);
  EXPECT_FALSE(verdict.safe);
  EXPECT_EQ(verdict.reason, SafetyReason::kObstacle);
  EXPECT_EQ(verdict.step, 0);
  // σ along x only does not reach the wall in y.
  shield.SetPositionUncertainty(Eigen::Vector3d(0.001, 0.0, 0.0));
  EXPECT_TRUE(shield.Evaluate(x, Eigen::Vector3d::Zero(), W).safe);
  // A σ that is not a number fails closed; σ = 0 restores the footprint.
  shield.SetPositionUncertainty(Eigen::Vector3d(kNaN, 0.0, 0.0));
  EXPECT_FALSE(shield.Evaluate(Hovering(0.0, 0.0, 1.0), Eigen::Vector3d::Zero(), W).safe);
  shield.SetPositionUncertainty(Eigen::Vector3d(0.0, -1e-3, 0.0));
  EXPECT_FALSE(shield.Evaluate(Hovering(0.0, 0.0, 1.0), Eigen::Vector3d::Zero(), W).safe);
  shield.SetPositionUncertainty(Eigen::Vector3d::Zero());
  EXPECT_TRUE(shield.Evaluate(x, Eigen::Vector3d::Zero(), W).safe);
}

TEST(DecoupledStateBlocks, FindsPermutedBlocksAndRejectsBadShapes) {
  // Two blocks {0, 2} and {1, 3}, plus an input acting on both of the second block's states.
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(0, 2) = 0.1;
  A(1, 1) = 0.9;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(2, 0) = 1.0;
  B(1, 1) = 0.5;
  B(3, 1) = 0.5;
  const auto blocks = DecoupledStateBlocks(A, B);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].states, (std::vector<int>{0, 2}));
  EXPECT_EQ(blocks[0].inputs, (std::vector<int>{0}));
  EXPECT_EQ(blocks[1].states, (std::vector<int>{1, 3}));
  EXPECT_EQ(blocks[1].inputs, (std::vector<int>{1}));
  EXPECT_EQ(DecoupledStateBlocks(Eigen::MatrixXd::Ones(3, 3), Eigen::MatrixXd::Zero(3, 1)).size(), 1u);
  EXPECT_THROW(DecoupledStateBlocks(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(DecoupledStateBlocks(Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
}

// The scratch space is overwritten by every decision: one shield deciding a sequence (with disturbance boxes
// of changing shape, flat in some coordinates, and unsafe early exits between) answers every field as a fresh
// shield does.
TEST(ReachabilityShield, ScratchSpaceCarriesNothingBetweenDecisions) {
  const auto model = DroneModel();
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(WallAtY(1.0));
  const ReachabilityShield reused(model.A_d, model.B_d, params);
  std::mt19937 rng(99);
  Eigen::VectorXd lower(6), upper(6);
  lower << -0.3, 0.0, 0.5, -0.3, -0.3, -0.3;
  upper << 0.3, 1.0, 1.5, 0.3, 0.3, 0.3;
  const Box states(lower, upper);
  const Box tilts(Eigen::VectorXd::Constant(3, -1.0), Eigen::VectorXd::Constant(3, 1.0));
  int safe = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::Vector3d du = UniformIn(tilts, rng) * (trial % 3 == 0 ? 0.3 : 0.02);
    const Box W = SymmetricW(trial % 4 == 0 ? 0.0 : 0.0005, trial % 7 == 0 ? 0.0 : 0.005);
    const ReachabilityShield fresh(model.A_d, model.B_d, params);
    const SafetyVerdict expected = fresh.Evaluate(x, du, W);
    const SafetyVerdict actual = reused.Evaluate(x, du, W);
    ASSERT_EQ(actual.safe, expected.safe) << "trial " << trial;
    ASSERT_EQ(actual.reason, expected.reason) << "trial " << trial;
    ASSERT_EQ(actual.step, expected.step) << "trial " << trial;
    ASSERT_EQ(actual.obstacle_index, expected.obstacle_index) << "trial " << trial;
    ASSERT_EQ(actual.detail, expected.detail) << "trial " << trial;
    safe += actual.safe;
  }
  EXPECT_GT(safe, 10);
  EXPECT_LT(safe, 190);
}

}  // namespace
}  // namespace skyshield::shield
