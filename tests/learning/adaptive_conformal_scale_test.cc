// Adaptive conformal inference of k (Gibbs & Candès 2021) aimed at N-step windows: the long-run window miss rate
// holds α on a coloured sequence with a distribution shift, to the bound (k_max − k_min)/(γ T) of its guarantee.
#include "learning/adaptive_conformal_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "learning/window_validity.h"

namespace skyshield::learning {
namespace {

struct WindowRun {
  std::int64_t windows = 0, misses = 0;
  std::int64_t second_half_windows = 0, second_half_misses = 0;
  double k_mid = 0.0;
  AdaptiveConformalScale scale;
  double k_wrong_sign = 3.0;  // the same update with the sign reversed, k ← k − γ(miss − α)
  double k() const { return k_wrong_sign_run ? k_wrong_sign : scale.k(); }
  bool k_wrong_sign_run = false;
};

/// T steps of w_t ∈ R (component vy of a box), AR(1) with lag-1 correlation 0.84 (the measured colour of w,
/// README) and a standard deviation that triples at T/2 (a shift). The predictor is fixed (μ̂ = 0, σ̂ = 1):
/// only k adapts. Every step publishes the box ±k and opens a window of N steps; each closed window updates k
/// with "some of its N values outside". `sign` = −1 runs the update with the wrong sign.
WindowRun RunWindows(int T, int N, double alpha, double gamma, double sign, unsigned seed) {
  constexpr double kRho = 0.84;
  WindowRun run{0, 0, 0, 0, 0.0, AdaptiveConformalScale(alpha, gamma, 3.0, 0.5, 30.0)};
  run.k_wrong_sign_run = sign < 0;
  WindowValidityTracker tracker(N);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  double e = 0.0;
  for (int t = 0; t < T; ++t) {
    if (t == T / 2) run.k_mid = run.k();
    State lower = State::Constant(-1e9), upper = State::Constant(1e9);
    lower(4) = -run.k();
    upper(4) = run.k();
    tracker.Open(static_cast<std::uint64_t>(t), lower, upper);
    e = kRho * e + std::sqrt(1.0 - kRho * kRho) * normal(rng);
    State w = State::Zero();
    w(4) = (t < T / 2 ? 1.0 : 3.0) * e;
    for (const WindowOutcome& o : tracker.Observe(w)) {
      const bool miss = o.missed[4];
      ++run.windows;
      run.misses += miss ? 1 : 0;
      if (static_cast<int>(o.tag) >= T / 2) {
        ++run.second_half_windows;
        run.second_half_misses += miss ? 1 : 0;
      }
      if (sign > 0) {
        run.scale.Update(miss);
      } else {
        run.k_wrong_sign = std::clamp(run.k_wrong_sign - gamma * ((miss ? 1.0 : 0.0) - alpha), 0.5, 30.0);
      }
    }
  }
  return run;
}

TEST(AdaptiveConformalScaleTest, LongRunWindowMissRateHoldsAlphaThroughAShift) {
  // α = (1 − 0.99)/3: the per-dimension target of 99 % validity over the three velocity dimensions.
  const double alpha = 0.01 / 3.0, gamma = 0.05;
  const int T = 400000, N = 10;
  const WindowRun run = RunWindows(T, N, alpha, gamma, +1.0, 11);
  const double rate = static_cast<double>(run.misses) / static_cast<double>(run.windows);
  // Without clamping Σ(miss − α) = (k_T − k_0)/γ exactly; k stayed inside (0.5, 30), so the rate is within
  // |k_T − k_0| / (γ T) of α. The stated tolerance: the k range over γ T.
  const double tolerance = (30.0 - 0.5) / (gamma * static_cast<double>(run.windows));
  RecordProperty("miss_rate", std::to_string(rate));
  RecordProperty("k_final", std::to_string(run.scale.k()));
  EXPECT_NEAR(rate, alpha, tolerance);
  EXPECT_NEAR(rate, alpha + (run.scale.k() - 3.0) / (gamma * static_cast<double>(run.windows)), 1e-12);
  // After the shift (σ × 3) k grows about 3× and the second half alone holds α as well.
  EXPECT_GT(run.scale.k(), 2.5 * run.k_mid);
  const double second = static_cast<double>(run.second_half_misses) / static_cast<double>(run.second_half_windows);
  EXPECT_NEAR(second, alpha, (30.0 - 0.5) / (gamma * static_cast<double>(run.second_half_windows)));
  EXPECT_EQ(run.scale.updates(), run.windows);
  EXPECT_DOUBLE_EQ(run.scale.MissRate(), rate);
}

TEST(AdaptiveConformalScaleTest, TheWrongSignDoesNotHoldAlpha) {
  const double alpha = 0.01 / 3.0, gamma = 0.05;
  const WindowRun run = RunWindows(100000, 10, alpha, gamma, -1.0, 11);
  const double rate = static_cast<double>(run.misses) / static_cast<double>(run.windows);
  // k runs away from the level that holds α, to one end of its range: every window misses, or none does.
  RecordProperty("wrong_sign_miss_rate", std::to_string(rate));
  EXPECT_TRUE(run.k() == 0.5 || run.k() == 30.0) << run.k();
  EXPECT_GT(std::abs(rate - alpha), 3.0 * (30.0 - 0.5) / (gamma * static_cast<double>(run.windows)));
}

TEST(AdaptiveConformalScaleTest, UpdateStepsAndClamp) {
  AdaptiveConformalScale s(0.1, 0.5, 3.0, 1.0, 4.0);
  s.Update(true);  // + γ(1 − α) = 0.45
  EXPECT_DOUBLE_EQ(s.k(), 3.45);
  s.Update(false);  // − γα = 0.05
  EXPECT_DOUBLE_EQ(s.k(), 3.40);
  for (int i = 0; i < 10; ++i) s.Update(true);
  EXPECT_DOUBLE_EQ(s.k(), 4.0);
  EXPECT_EQ(s.misses(), 11);
  EXPECT_EQ(s.updates(), 12);
  EXPECT_DOUBLE_EQ(AdaptiveConformalScale(0.1, 0.5, 9.0, 1.0, 4.0).k(), 4.0);  // k_0 clamped
  EXPECT_TRUE(std::isnan(AdaptiveConformalScale(0.1, 0.5, 3.0, 1.0, 4.0).MissRate()));
}

TEST(AdaptiveConformalScaleTest, Throws) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AdaptiveConformalScale(0.0, 0.1, 3.0, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(1.0, 0.1, 3.0, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(nan, 0.1, 3.0, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, 0.0, 3.0, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, std::numeric_limits<double>::infinity(), 3.0, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, 0.1, nan, 1.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, 0.1, 3.0, 0.0, 4.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, 0.1, 3.0, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(AdaptiveConformalScale(0.1, 0.1, 3.0, 1.0, nan), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
