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
  s.sim_time_s = 0.02 * static_cast<double>(seq);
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

// One state with seq 2⁶³ (hostile or corrupt) used to latch every service's gate: every later real state was
// "stale" for the rest of the flight.
TEST(SequenceGateTest, OneHugeSequenceNumberDoesNotLatchTheGate) {
  SequenceGate gate;
  for (uint64_t k = 0; k < 10; ++k) ASSERT_EQ(gate.Offer(k, 0.02 * k), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(uint64_t{1} << 63, 1e9), SequenceGate::Result::kJump);
  EXPECT_EQ(gate.Offer(std::numeric_limits<uint64_t>::max()), SequenceGate::Result::kJump);
  EXPECT_EQ(gate.Offer(10, 0.2), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(20, 0.4), SequenceGate::Result::kAccepted);   // a jump of exactly max_forward_jump
  EXPECT_EQ(gate.Offer(31, 0.62), SequenceGate::Result::kJump);      // one more
  EXPECT_EQ(gate.last(), std::optional<uint64_t>(20));
  EXPECT_EQ(gate.resynchronisations(), 0u);
}

TEST(SequenceGateTest, ResynchronisesToAStreamThatTrulyMoved) {
  SequenceGate gate;
  for (uint64_t k = 0; k < 5; ++k) ASSERT_EQ(gate.Offer(k, 0.02 * k), SequenceGate::Result::kAccepted);
  // A 2 s partition: the gateway's stream continues 100 steps later; the third consecutive state is taken up.
  EXPECT_EQ(gate.Offer(105, 2.10), SequenceGate::Result::kJump);
  EXPECT_EQ(gate.Offer(106, 2.12), SequenceGate::Result::kJump);
  EXPECT_EQ(gate.Offer(107, 2.14), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(108, 2.16), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.resynchronisations(), 1u);
  // A restarted stream from 0 likewise; isolated hostile samples in between break the run and start it over.
  EXPECT_EQ(gate.Offer(0, 0.0), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.Offer(1, 0.02), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.Offer(uint64_t{1} << 63, 5.0), SequenceGate::Result::kJump);
  EXPECT_EQ(gate.Offer(2, 0.04), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.Offer(3, 0.06), SequenceGate::Result::kStale);
  EXPECT_EQ(gate.Offer(4, 0.08), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.last(), std::optional<uint64_t>(4));
  EXPECT_EQ(gate.resynchronisations(), 2u);
}

TEST(SequenceGateTest, ALaterSequenceNumberMustComeWithALaterTime) {
  SequenceGate gate;
  ASSERT_EQ(gate.Offer(10, 0.20), SequenceGate::Result::kAccepted);
  EXPECT_EQ(gate.Offer(11, 0.10), SequenceGate::Result::kTimeBackward);
  EXPECT_EQ(gate.Offer(11, 0.20), SequenceGate::Result::kTimeBackward);  // not advancing either
  EXPECT_EQ(gate.Offer(11, 0.22), SequenceGate::Result::kAccepted);
  EXPECT_STREQ(RejectionReason(SequenceGate::Result::kTimeBackward), "time does not advance with seq");
  EXPECT_THROW(SequenceGate(SequenceGate::Options{0, 3}), std::invalid_argument);
  EXPECT_THROW(SequenceGate(SequenceGate::Options{5, 0}), std::invalid_argument);
}

TEST(AcceptStateTest, AStateWhoseTimeGoesBackIsRejectedAndCountedNotThrown) {
  SequenceGate gate;
  RejectionCounter rejections;
  ASSERT_TRUE(AcceptState(State(50), "cf1", gate, rejections));
  StateSample back = State(51);
  back.sim_time_s = 0.5;  // state 50 was at 1.0 s
  EXPECT_FALSE(AcceptState(back, "cf1", gate, rejections));
  EXPECT_EQ(rejections.count("state"), 1u);
  EXPECT_NE(rejections.Summary().find("time does not advance with seq"), std::string::npos) << rejections.Summary();
  EXPECT_TRUE(AcceptState(State(51), "cf1", gate, rejections));
}

TEST(SingleWriterGateTest, OneWriterAtATimeAndATakeOverAfterSilence) {
  const WriterId mission{1}, intruder{2}, restarted{3};
  SingleWriterGate gate(50);
  EXPECT_TRUE(gate.Offer(mission, 0));
  EXPECT_FALSE(gate.Offer(intruder, 10));
  EXPECT_TRUE(gate.Offer(mission, 40));
  EXPECT_FALSE(gate.Offer(intruder, 89));   // heard 49 steps ago: alive
  EXPECT_TRUE(gate.Offer(restarted, 90));   // 50 steps of silence: gone
  EXPECT_FALSE(gate.Offer(mission, 91));    // the old one is now the other writer
  EXPECT_EQ(gate.writer(), std::optional<WriterId>(restarted));
  EXPECT_FALSE(gate.Offer(intruder, 5));    // a step counter that went back counts as alive
  EXPECT_THROW(SingleWriterGate(0), std::invalid_argument);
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

MocapPoseSample MocapPose() {
  MocapPoseSample m;
  m.drone_id = "cf1";
  m.seq = 12;
  m.stamp_ns = 1700000000000000000;
  m.position_m << 0.5, -1.0, 0.8;
  m.quaternion_xyzw << 0.0, 0.0, 0.70710678118654752, 0.70710678118654752;  // 90° about z
  return m;
}

TEST(CheckMocapPoseTest, AcceptsAValidPose) { EXPECT_EQ(CheckMocapPose(MocapPose(), "cf1"), std::nullopt); }

TEST(CheckMocapPoseTest, RejectsAnotherDroneOrATooLongId) {
  EXPECT_EQ(CheckMocapPose(MocapPose(), "cf2"), "wrong drone 'cf1'");
  MocapPoseSample m = MocapPose();
  m.drone_id = std::string(65, 'x');
  EXPECT_EQ(CheckMocapPose(m, m.drone_id), "drone_id too long");
}

TEST(CheckMocapPoseTest, RejectsANonFiniteOrFarPosition) {
  for (double bad : {kNaN, kInf, -kInf}) {
    MocapPoseSample m = MocapPose();
    m.position_m.y() = bad;
    EXPECT_EQ(CheckMocapPose(m, "cf1"), "non-finite mocap position") << bad;
  }
  MocapPoseSample far = MocapPose();
  far.position_m.z() = 1000.5;
  EXPECT_EQ(CheckMocapPose(far, "cf1"), "mocap position out of range");
  far.position_m.z() = -1000.0;  // the limit itself is in range
  EXPECT_EQ(CheckMocapPose(far, "cf1"), std::nullopt);
}

TEST(CheckMocapPoseTest, RejectsANonFiniteOrNonUnitQuaternion) {
  MocapPoseSample nan = MocapPose();
  nan.quaternion_xyzw.w() = kNaN;
  EXPECT_EQ(CheckMocapPose(nan, "cf1"), "non-finite mocap quaternion");
  MocapPoseSample zero = MocapPose();
  zero.quaternion_xyzw.setZero();
  EXPECT_EQ(CheckMocapPose(zero, "cf1"), "mocap quaternion not of unit norm");
  MocapPoseSample off = MocapPose();
  off.quaternion_xyzw << 0.0, 0.0, 0.0, 1.0011;  // norm 1.0011: beyond 1e-3
  EXPECT_EQ(CheckMocapPose(off, "cf1"), "mocap quaternion not of unit norm");
  off.quaternion_xyzw << 0.0, 0.0, 0.0, 1.0009;  // within 1e-3
  EXPECT_EQ(CheckMocapPose(off, "cf1"), std::nullopt);
}

}  // namespace
}  // namespace skyshield::loop
