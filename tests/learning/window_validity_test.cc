// N-step windows of the verdict-validity check (DESIGN §3) on hand-built sequences whose answer is known: a value
// exactly on the boundary, a miss at the last step of a window, windows that straddle the end, a gap.
#include "learning/window_validity.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

State Box(double half) { return State::Constant(half); }

State W(double vy) {
  State w = State::Zero();
  w(4) = vy;
  return w;
}

TEST(WindowValidityTrackerTest, AValueOnTheBoundaryIsInside) {
  WindowValidityTracker t(2);
  t.Open(7, -Box(0.01), Box(0.01));
  EXPECT_TRUE(t.Observe(W(0.01)).empty());
  const auto& closed = t.Observe(W(-0.01));
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].tag, 7u);
  EXPECT_TRUE(closed[0].valid());
  EXPECT_EQ(closed[0].values_outside, 0);
}

TEST(WindowValidityTrackerTest, AMissAtTheLastStepOfTheWindowInvalidatesOnlyTheWindowsThatContainIt) {
  // N = 3, a window opened at every step t = 0 … 5; w_t = 0 except w_4 = 0.02 outside ±0.01 in vy.
  constexpr int kN = 3;
  WindowValidityTracker t(kN);
  std::vector<WindowOutcome> outcomes;
  for (int step = 0; step < 6; ++step) {
    t.Open(static_cast<std::uint64_t>(step), -Box(0.01), Box(0.01));
    for (const WindowOutcome& o : t.Observe(W(step == 4 ? 0.02 : 0.0))) outcomes.push_back(o);
  }
  // Windows 0 … 3 closed (window t closes at step t + 2); window 2 = {w_2, w_3, w_4} misses at its last step,
  // window 1 = {w_1, w_2, w_3} ends just before it.
  ASSERT_EQ(outcomes.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(outcomes[k].tag, static_cast<std::uint64_t>(k));
  EXPECT_TRUE(outcomes[0].valid());
  EXPECT_TRUE(outcomes[1].valid());
  EXPECT_FALSE(outcomes[2].valid());
  EXPECT_FALSE(outcomes[3].valid());
  EXPECT_TRUE(outcomes[2].missed[4]);
  EXPECT_FALSE(outcomes[2].missed[3]);
  EXPECT_EQ(outcomes[2].values_outside, 1);
  // Windows 4 and 5 straddle the end: still open, undecidable.
  EXPECT_EQ(t.OpenTags(), (std::vector<std::uint64_t>{4, 5}));
  EXPECT_EQ(t.open_windows(), 2);
}

TEST(WindowValidityTrackerTest, AGapAbandonsEveryOpenWindow) {
  WindowValidityTracker t(3);
  t.Open(1, -Box(1), Box(1));
  t.Observe(W(0));
  t.Open(2, -Box(1), Box(1));
  EXPECT_EQ(t.Abandon(), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(t.open_windows(), 0);
  // After the gap the tracker starts afresh: a window opened now closes after N more values.
  t.Open(3, -Box(1), Box(1));
  EXPECT_TRUE(t.Observe(W(0)).empty());
  EXPECT_TRUE(t.Observe(W(0)).empty());
  ASSERT_EQ(t.Observe(W(0)).size(), 1u);
}

TEST(WindowValidityTrackerTest, HorizonOneIsPerStepCoverage) {
  WindowValidityTracker t(1);
  t.Open(0, -Box(0.01), Box(0.01));
  ASSERT_EQ(t.Observe(W(0.011)).size(), 1u);
  t.Open(1, -Box(0.01), Box(0.01));
  EXPECT_TRUE(t.Observe(W(0.0))[0].valid());
}

TEST(WindowValidityTrackerTest, Throws) {
  EXPECT_THROW(WindowValidityTracker(0), std::invalid_argument);
  WindowValidityTracker t(2);
  State nan_box = Box(1);
  nan_box(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.Open(0, -Box(1), nan_box), std::invalid_argument);
  EXPECT_THROW(t.Open(0, Box(1), -Box(1)), std::invalid_argument);  // lower > upper
  t.Open(0, -Box(1), Box(1));
  t.Open(1, -Box(1), Box(1));
  EXPECT_THROW(t.Open(2, -Box(1), Box(1)), std::invalid_argument);  // N open already
  State nan_w = W(0);
  nan_w(0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(t.Observe(nan_w), std::invalid_argument);
  EXPECT_EQ(t.open_windows(), 2);
}

TEST(ValidityCountsTest, SharesOfHandCountedWindows) {
  ValidityCounts c;
  EXPECT_TRUE(std::isnan(c.Validity()));
  EXPECT_TRUE(std::isnan(c.UndecidableShare()));
  EXPECT_TRUE(std::isnan(c.PerValueMissRate()));
  WindowOutcome valid, invalid;
  invalid.missed[4] = true;
  invalid.values_outside = 2;
  c.Add(valid, 10);
  c.Add(valid, 10);
  c.Add(valid, 10);
  c.Add(invalid, 10);
  c.AddUndecidable(UndecidableReason::kEndOfFlight);
  c.AddUndecidable(UndecidableReason::kGroundContact);
  EXPECT_EQ(c.verdicts, 6);
  EXPECT_EQ(c.decided(), 4);
  EXPECT_EQ(c.undecidable(), 2);
  EXPECT_DOUBLE_EQ(c.Validity(), 0.75);  // undecidable windows are not counted as valid
  EXPECT_DOUBLE_EQ(c.UndecidableShare(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(c.PerValueMissRate(), 2.0 / 240.0);
  EXPECT_EQ(c.missed[4], 1);
  ValidityCounts d;
  d.AddUndecidable(UndecidableReason::kUnknownBox);
  d.AddUndecidable(UndecidableReason::kMissingState);
  c.Merge(d);
  EXPECT_EQ(c.verdicts, 8);
  EXPECT_EQ(c.undecidable_unknown_box, 1);
  EXPECT_EQ(c.undecidable_missing, 1);
  EXPECT_DOUBLE_EQ(c.Validity(), 0.75);
}

TEST(ImpliedPerValueMissRateTest, InvertsIndependentValues) {
  // (1 − p)^60 = 0.99 → p = 1 − 0.99^{1/60} ≈ 1.675e-4 (N = 10, six components).
  const double p = ImpliedPerValueMissRate(0.99, 60);
  EXPECT_NEAR(std::pow(1.0 - p, 60), 0.99, 1e-14);
  EXPECT_NEAR(p, 1.675e-4, 1e-7);
  EXPECT_DOUBLE_EQ(ImpliedPerValueMissRate(1.0, 60), 0.0);
  EXPECT_DOUBLE_EQ(ImpliedPerValueMissRate(0.0, 60), 1.0);
  EXPECT_TRUE(std::isnan(ImpliedPerValueMissRate(std::numeric_limits<double>::quiet_NaN(), 60)));
  EXPECT_THROW(ImpliedPerValueMissRate(1.5, 60), std::invalid_argument);
  EXPECT_THROW(ImpliedPerValueMissRate(0.5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
