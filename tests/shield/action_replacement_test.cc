// The action replacement unit (paper eq. 13): safe proposals pass unchanged, unsafe ones become the LQR backup.
#include "shield/action_replacement.h"

#include <gtest/gtest.h>

#include "shield/reachability_shield.h"
#include "shield_test_support.h"

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::DroneShieldParams;
using testing::SymmetricW;

TEST(ActionReplacement, SafeProposalPassesAndUnsafeOneIsReplacedByTheClippedLqr) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const ReachabilityShield shield(model.A_d, model.B_d, DroneShieldParams(p));
  const control::LqrBackupController backup(model, p, control::LqrWeights::Default(p));
  const ActionReplacement replacement(shield, backup, p);
  dynamics::State x;
  x << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  dynamics::State goal = x;
  goal(1) = 0.1;

  const dynamics::Input hover = p.HoverInput();
  const ShieldDecision pass = replacement.Decide(x, goal, hover, SymmetricW(0.0005, 0.005));
  EXPECT_TRUE(pass.verdict.safe);
  EXPECT_EQ(pass.source, CommandSource::kPolicy);
  EXPECT_EQ(pass.command, hover);

  const dynamics::Input reckless(p.HoverThrustN(), 0.0, p.max_tilt_rad);
  const ShieldDecision replaced = replacement.Decide(x, goal, reckless, SymmetricW(0.0005, 0.005));
  EXPECT_FALSE(replaced.verdict.safe);
  EXPECT_EQ(replaced.source, CommandSource::kBackup);
  EXPECT_TRUE(replaced.command.isApprox(backup.Command(x, goal)));
  EXPECT_TRUE((replaced.command.array() >= p.InputLower().array()).all());
  EXPECT_TRUE((replaced.command.array() <= p.InputUpper().array()).all());
}

TEST(ActionReplacement, NonFiniteStateGivesHoverFromTheBackupSide) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const ReachabilityShield shield(model.A_d, model.B_d, DroneShieldParams(p));
  const control::LqrBackupController backup(model, p, control::LqrWeights::Default(p));
  const ActionReplacement replacement(shield, backup, p);
  dynamics::State x = dynamics::State::Zero();
  x(0) = std::numeric_limits<double>::infinity();
  const ShieldDecision decision = replacement.Decide(x, dynamics::State::Zero(), p.HoverInput(), SymmetricW(0, 0.005));
  EXPECT_FALSE(decision.verdict.safe);
  EXPECT_EQ(decision.verdict.reason, SafetyReason::kInvalidInput);
  EXPECT_EQ(decision.source, CommandSource::kBackup);
  EXPECT_EQ(decision.command, p.HoverInput());
}

}  // namespace
}  // namespace skyshield::shield
