// The shield with the two recoverability constructions (ShieldParams::recovery_sets, DESIGN §3): the feedback
// sets accept everything the open-loop sets accept and more, the shield's feedback decision equals a reference
// built from FeedbackRecoverableSets block by block with one j for all blocks, and its preconditions.
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "dynamics/prediction_model.h"
#include "shield/block_structure.h"
#include "shield/feedback_recoverable_sets.h"
#include "shield/reachability_shield.h"
#include "shield/reachable_sets.h"
#include "shield_test_support.h"

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::DroneShieldParams;
using testing::SymmetricW;
using testing::UniformIn;
using zonotope::Box;

ShieldParams WithRecovery(RecoverySets recovery) {
  ShieldParams params = DroneShieldParams();
  params.recovery_sets = recovery;
  // A wall on the y side, so that condition (a) is exercised too.
  params.obstacles.push_back(zonotope::ConvexPrism({{-1.0, 0.6}, {1.0, 0.6}, {1.0, 0.8}, {-1.0, 0.8}}, 0.0, 3.0));
  return params;
}

// φ with feedback sets, from the public pieces: per block Z_k's projection ⊆ the block's P_j, one j for all.
bool ReferenceFeedbackSafe(const dynamics::DiscreteLinearModel& model, const ShieldParams& params,
                           const Eigen::VectorXd& x, const Eigen::VectorXd& du, const Box& W) {
  const int N = params.horizon_steps;
  std::vector<std::vector<std::optional<polytope::HPolytope>>> P;
  const auto blocks = DecoupledStateBlocks(model.A_d, model.B_d);
  for (const StateBlock& b : blocks) {
    const Eigen::VectorXd x_b = x(b.states), h_b = params.target_half_widths(b.states);
    const Box U_b(params.deviation_input_box.lower()(b.inputs), params.deviation_input_box.upper()(b.inputs));
    P.push_back(FeedbackRecoverableSets(model.A_d(b.states, b.states), model.B_d(b.states, b.inputs),
                                        Box(x_b - h_b, x_b + h_b), U_b, Box(W.lower()(b.states), W.upper()(b.states)), N));
  }
  return testing::ReferenceSafeWith(model, params, x, du, W, [&](int, const zonotope::Zonotope& Zk) {
    for (int j = 0; j <= N; ++j) {
      bool in_every_block = true;
      for (size_t b = 0; b < blocks.size() && in_every_block; ++b) {
        const auto& set = P[b][static_cast<size_t>(j)];
        const zonotope::Zonotope Z_b = Zk.Project(blocks[b].states);
        in_every_block = set && set->ContainsZonotope(Z_b.center(), Z_b.generators());
      }
      if (in_every_block) return true;
    }
    return false;
  });
}

TEST(ReachabilityShieldRecoverySets, FeedbackAcceptsEverythingOpenLoopAcceptsAndMore) {
  std::mt19937 rng(41);
  const auto model = DroneModel();
  const ReachabilityShield open_loop(model.A_d, model.B_d, WithRecovery(RecoverySets::kOpenLoop));
  const ReachabilityShield feedback(model.A_d, model.B_d, WithRecovery(RecoverySets::kFeedback));
  const Box states(Eigen::VectorXd((Eigen::VectorXd(6) << -0.2, -0.2, 0.8, -0.3, -0.3, -0.3).finished()),
                   Eigen::VectorXd((Eigen::VectorXd(6) << 0.2, 0.4, 1.2, 0.3, 0.3, 0.3).finished()));
  const Box& U = open_loop.params().deviation_input_box;
  const Box actions(U.lower() * 0.3, U.upper() * 0.3);
  int both = 0, feedback_only = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::VectorXd du = UniformIn(actions, rng);
    const Box W = SymmetricW(0.0005 + 0.002 * (trial % 3), 0.002 + 0.01 * (trial % 4));
    const SafetyVerdict ol = open_loop.Evaluate(x, du, W);
    const SafetyVerdict fb = feedback.Evaluate(x, du, W);
    if (ol.safe) {
      EXPECT_TRUE(fb.safe) << "trial " << trial << ": " << fb.detail;
      ++both;
    } else if (fb.safe) {
      ++feedback_only;
    }
  }
  EXPECT_GT(both, 30);
  EXPECT_GT(feedback_only, 0);  // measured: 8 of 600 (the held action's Z_k, not the recovery, binds mostly)
}

TEST(ReachabilityShieldRecoverySets, FeedbackDecisionEqualsTheBlockwiseReference) {
  std::mt19937 rng(43);
  const auto model = DroneModel();
  const ShieldParams params = WithRecovery(RecoverySets::kFeedback);
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box states(Eigen::VectorXd((Eigen::VectorXd(6) << -0.2, -0.2, 0.8, -0.3, -0.3, -0.3).finished()),
                   Eigen::VectorXd((Eigen::VectorXd(6) << 0.2, 0.4, 1.2, 0.3, 0.3, 0.3).finished()));
  const Box actions(params.deviation_input_box.lower() * 0.3, params.deviation_input_box.upper() * 0.3);
  int safe = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::VectorXd du = UniformIn(actions, rng);
    // Biased, asymmetric boxes: the translations t_j carry c_W.
    const Box radii(Eigen::VectorXd((Eigen::VectorXd(6) << 2e-4, 2e-4, 2e-4, 1e-3, 1e-3, 1e-3).finished()),
                    Eigen::VectorXd((Eigen::VectorXd(6) << 3e-3, 3e-3, 3e-3, 3e-2, 3e-2, 3e-2).finished()));
    const Eigen::VectorXd r = UniformIn(radii, rng);
    const Eigen::VectorXd c = UniformIn(Box(-0.3 * r, 0.3 * r), rng);
    const Box W(c - r, c + r);
    const bool expected = ReferenceFeedbackSafe(model, params, x, du, W);
    const SafetyVerdict verdict = shield.Evaluate(x, du, W);
    EXPECT_EQ(verdict.safe, expected) << "trial " << trial << ": " << verdict.detail;
    safe += verdict.safe;
  }
  EXPECT_GT(safe, 15);  // measured: 22 of 300
  EXPECT_LT(safe, 285);
}

// A perfect hover with W = ±(2.7 mm, v) per step: proven with open-loop sets up to v ≈ 0.0251 m/s, with feedback
// sets up to v ≈ 0.0265 m/s (both found by bisection on this model); between the two only feedback proves it,
// above both neither does.
TEST(ReachabilityShieldRecoverySets, HoverBetweenTheTwoLimitsIsProvenOnlyWithFeedback) {
  const auto model = DroneModel();
  const ReachabilityShield open_loop(model.A_d, model.B_d, WithRecovery(RecoverySets::kOpenLoop));
  const ReachabilityShield feedback(model.A_d, model.B_d, WithRecovery(RecoverySets::kFeedback));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  const Box W = SymmetricW(0.0027, 0.0258);
  const SafetyVerdict ol = open_loop.Evaluate(x, Eigen::Vector3d::Zero(), W);
  EXPECT_FALSE(ol.safe);
  EXPECT_EQ(ol.reason, SafetyReason::kNotRecoverable);
  const SafetyVerdict fb = feedback.Evaluate(x, Eigen::Vector3d::Zero(), W);
  EXPECT_TRUE(fb.safe) << fb.detail;
  EXPECT_TRUE(open_loop.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.0027, 0.0245)).safe);
  const SafetyVerdict above = feedback.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.0027, 0.0275));
  EXPECT_FALSE(above.safe);
  EXPECT_EQ(above.reason, SafetyReason::kNotRecoverable);
}

TEST(ReachabilityShieldRecoverySets, FeedbackFailsClosedOnBadInput) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, WithRecovery(RecoverySets::kFeedback));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(2) = 1.0;
  EXPECT_EQ(shield.Evaluate(x, Eigen::Vector3d::Constant(10.0), SymmetricW(0.0, 0.0)).reason, SafetyReason::kInputOutsideU);
  x(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(shield.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.0, 0.0)).reason, SafetyReason::kInvalidInput);
  // T ⊖ W empty: no P_j beyond T, and a moving Z_1 is in none.
  x(0) = 0.0;
  const SafetyVerdict v = shield.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.0005, 0.2));
  EXPECT_FALSE(v.safe);
  EXPECT_EQ(v.reason, SafetyReason::kNotRecoverable);
  EXPECT_NE(v.detail.find("P_j"), std::string::npos) << v.detail;
}

TEST(ReachabilityShieldRecoverySets, BlocksAboveTheFeedbackLimitUseOpenLoopSets) {
  auto model = DroneModel();
  model.A_d(3, 4) = 1e-3;  // couples x and y: one 4-D block (and z)
  // The 4-D block takes Ω_j, z keeps P_j: the decision is then that of open-loop on the coupled block.
  const ReachabilityShield mixed(model.A_d, model.B_d, WithRecovery(RecoverySets::kFeedback));
  const ReachabilityShield open_loop(model.A_d, model.B_d, WithRecovery(RecoverySets::kOpenLoop));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(2) = 1.0;
  EXPECT_TRUE(open_loop.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.001, 0.01)).safe);
  EXPECT_TRUE(mixed.Evaluate(x, Eigen::Vector3d::Zero(), SymmetricW(0.001, 0.01)).safe);
  ShieldParams bad = WithRecovery(RecoverySets::kFeedback);
  bad.recovery_sets = static_cast<RecoverySets>(7);
  EXPECT_THROW(bad.Validate(6, 3), std::invalid_argument);
  bad = WithRecovery(RecoverySets::kFeedback);
  bad.feedback_max_block_states = 4;
  EXPECT_THROW(bad.Validate(6, 3), std::invalid_argument);
  bad.feedback_max_block_states = 0;
  EXPECT_THROW(bad.Validate(6, 3), std::invalid_argument);
  EXPECT_STREQ(RecoverySetsName(RecoverySets::kFeedback), "feedback");
  EXPECT_STREQ(RecoverySetsName(RecoverySets::kOpenLoop), "open_loop");
}


// The attitude-lag model (8-D: [x, v_x, θ], [y, v_y, φ], [z, v_z]): open-loop everywhere, or P_j where a block has
// at most 2 states (z) and Ω_j in the 3-D blocks. Per block Ω_j ⊆ P_j, so every verdict proven open-loop is proven
// by the mixed construction. (P_j on the 3-D blocks is not compared here: the facet-clipping sets reach the row
// capacity at j = 10 for this model, 462 rows at j = 9, and fail closed there; README "The attitude-lag model".)
TEST(ReachabilityShieldRecoverySets, OnTheAttitudeLagModelTheMixedConstructionProvesAtLeastOpenLoop) {
  std::mt19937 rng(47);
  dynamics::PredictionModelConfig lag;
  lag.kind = dynamics::PlantModelKind::kAttitudeLag;
  lag.attitude_time_constant_s = 0.05;
  const dynamics::PredictionModel model(lag, dynamics::QuadrotorParams{}, 0.02);
  const auto shield_with = [&](RecoverySets recovery) {
    ShieldParams params = WithRecovery(recovery);
    params.target_half_widths = model.TargetHalfWidths(params.target_half_widths);
    params.feedback_max_block_states = 2;
    return ReachabilityShield(model.discrete().A_d, model.discrete().B_d, params);
  };
  const ReachabilityShield open_loop = shield_with(RecoverySets::kOpenLoop);
  const ReachabilityShield mixed = shield_with(RecoverySets::kFeedback);
  const Box states(Eigen::VectorXd((Eigen::VectorXd(8) << -0.2, -0.2, 0.8, -0.3, -0.3, -0.3, -0.1, -0.1).finished()),
                   Eigen::VectorXd((Eigen::VectorXd(8) << 0.2, 0.4, 1.2, 0.3, 0.3, 0.3, 0.1, 0.1).finished()));
  const Box& U = open_loop.params().deviation_input_box;
  const Box actions(U.lower() * 0.3, U.upper() * 0.3);
  int ol_safe = 0, mixed_safe = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::VectorXd x = UniformIn(states, rng);
    const Eigen::VectorXd du = UniformIn(actions, rng);
    Eigen::VectorXd lower, upper;
    const Box W6 = SymmetricW(0.0005 + 0.0005 * (trial % 3), 0.004 + 0.004 * (trial % 4));
    model.ExtendDisturbanceBox(W6.lower(), W6.upper(), &lower, &upper);
    const Box W(lower, upper);
    const SafetyVerdict ol = open_loop.Evaluate(x, du, W);
    const SafetyVerdict mx = mixed.Evaluate(x, du, W);
    if (ol.safe) {
      EXPECT_TRUE(mx.safe) << "trial " << trial << ": " << mx.detail;
    }
    ol_safe += ol.safe;
    mixed_safe += mx.safe;
  }
  EXPECT_GT(ol_safe, 10);
  EXPECT_GE(mixed_safe, ol_safe);
}

}  // namespace
}  // namespace skyshield::shield
