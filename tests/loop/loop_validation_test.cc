// common/loop: CheckProposal (the policy's samples as the verifier sees them), the sequence gate and
// AcceptState (every service's gate for `state`).
#include "loop/loop_validation.h"

#include <limits>

#include <gtest/gtest.h>

namespace skyshield::loop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ProposalSample Proposal() {
  ProposalSample p;
  p.drone_id = "cf1";
  p.state_seq = 7;
  p.u << 0.33, 0.01, -0.02;
  p.training_loss = 0.5;
  return p;
}

StateSample State(uint64_t seq) {
  StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.x << 0.0, 1.0, 0.5, 0.0, 0.0, 0.0;
  return s;
}

TEST(CheckProposalTest, AcceptsAValidProposal) { EXPECT_EQ(CheckProposal(Proposal(), "cf1"), std::nullopt); }

TEST(CheckProposalTest, AcceptsZeroLossBeforeTheFirstTrainingStep) {
  ProposalSample p = Proposal();
  p.training_loss = 0.0;
  EXPECT_EQ(CheckProposal(p, "cf1"), std::nullopt);
}

TEST(CheckProposalTest, RejectsAnotherDrone) {
  EXPECT_EQ(CheckProposal(Proposal(), "cf2"), std::optional<std::string>("wrong drone 'cf1'"));
}

TEST(CheckProposalTest, RejectsATooLongDroneId) {
  ProposalSample p = Proposal();
  p.drone_id = std::string(65, 'x');
  EXPECT_EQ(CheckProposal(p, p.drone_id), std::optional<std::string>("drone_id too long"));
}

TEST(CheckProposalTest, RejectsANonFiniteAction) {
  for (int i = 0; i < 3; ++i) {
    for (double bad : {kNaN, kInf, -kInf}) {
      ProposalSample p = Proposal();
      p.u(i) = bad;
      EXPECT_EQ(CheckProposal(p, "cf1"), std::optional<std::string>("non-finite action")) << "u(" << i << ") = " << bad;
    }
  }
}

TEST(CheckProposalTest, RejectsANegativeOrNonFiniteLoss) {
  for (double bad : {-1e-12, -1.0, kNaN, kInf}) {
    ProposalSample p = Proposal();
    p.training_loss = bad;
    EXPECT_EQ(CheckProposal(p, "cf1"), std::optional<std::string>("training loss not a finite non-negative number"))
        << bad;
  }
}

TEST(SequenceGateTest, AcceptsStrictlyIncreasingSequenceNumbers) {
  SequenceGate gate;
  EXPECT_EQ(gate.last(), std::nullopt);
  EXPECT_EQ(gate.Offer(0), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(1), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(5), SequenceGate::Result::kAccepted);  // gaps are fine (lost samples)
  EXPECT_EQ(gate.last(), std::optional<uint64_t>(5));
}

TEST(SequenceGateTest, RefusesRepeatsAndOlderNumbersWithoutMovingBack) {
  SequenceGate gate;
  ASSERT_EQ(gate.Offer(10), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(10), SequenceGate::Result::kRepeated);
  EXPECT_EQ(gate.Offer(9), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.Offer(0), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.last(), std::optional<uint64_t>(10));
  EXPECT_EQ(gate.Offer(11), SequenceGate::Result::kAccepted);
}

TEST(SequenceGateTest, ResetStartsOver) {
  SequenceGate gate;
  ASSERT_EQ(gate.Offer(10), SequenceGate::Result::kAccepted);
  gate.Reset();
  EXPECT_EQ(gate.last(), std::nullopt);
  EXPECT_EQ(gate.Offer(3), SequenceGate::Result::kAccepted);
}

TEST(SequenceGateTest, HandlesTheLargestSequenceNumber) {
  SequenceGate gate;
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  EXPECT_EQ(gate.Offer(max), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(max), SequenceGate::Result::kRepeated);
  EXPECT_EQ(gate.Offer(0), SequenceGate::Result::kStale);
}

TEST(AcceptStateTest, CountsEachRejectionUnderState) {
  SequenceGate gate;
  RejectionCounter rejections;
  EXPECT_TRUE(AcceptState(State(1), "cf1", gate, rejections));
  EXPECT_FALSE(AcceptState(State(1), "cf1", gate, rejections));  // repeated
  EXPECT_FALSE(AcceptState(State(0), "cf1", gate, rejections));  // stale
  StateSample bad = State(2);
  bad.x(0) = kNaN;
  EXPECT_FALSE(AcceptState(bad, "cf1", gate, rejections));
  EXPECT_FALSE(AcceptState(State(2), "cf2", gate, rejections));  // another drone
  EXPECT_EQ(rejections.count("state"), 4u);
  EXPECT_EQ(rejections.total(), 4u);
  // A rejected sample does not move the gate: state(2) is still accepted.
  EXPECT_TRUE(AcceptState(State(2), "cf1", gate, rejections));
}

TEST(CheckStateTest, RejectsABadPositionStandardDeviation) {
  StateSample s = State(3);
  s.position_std_m << 1e-4, 1e-4, 1e-4;
  EXPECT_EQ(CheckState(s, "cf1"), std::nullopt);
  for (const double bad : {kNaN, kInf, -1e-4, 2.0}) {
    s.position_std_m(1) = bad;
    EXPECT_NE(CheckState(s, "cf1"), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace skyshield::loop
