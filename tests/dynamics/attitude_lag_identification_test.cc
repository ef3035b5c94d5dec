#include "dynamics/attitude_lag_identification.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace skyshield::dynamics {
namespace {

constexpr double kPeriodS = 0.02;

// n transitions of θ_{k+1} = a θ_k + (1 − a) θ_c,k + ε_k, ε_k ~ N(0, noise²), with a command that changes every
// few steps (a step sequence like the LQR's tilt commands).
std::vector<AttitudeTransition> LagData(double tau_s, int n, double noise_std_rad, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> command(-0.2, 0.2);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double a = std::exp(-kPeriodS / tau_s);
  std::vector<AttitudeTransition> out;
  double theta = 0.0, theta_c = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k % 7 == 0) theta_c = command(rng);
    const double next = a * theta + (1.0 - a) * theta_c + noise_std_rad * noise(rng);
    out.push_back({theta, theta_c, next});
    theta = next;
  }
  return out;
}

TEST(FitAttitudeLagTest, NoiseFreeLagGivesTauExactly) {
  const std::vector<AttitudeTransition> data = LagData(0.05, 500, 0.0, 1);
  const AttitudeLagFit fit = FitAttitudeLag(data, kPeriodS);
  EXPECT_NEAR(fit.tau_s, 0.05, 1e-9);
  EXPECT_NEAR(fit.a, std::exp(-kPeriodS / 0.05), 1e-12);
  EXPECT_EQ(fit.samples, 500);
  EXPECT_EQ(fit.rejected_nonfinite, 0);
  EXPECT_LT(fit.residual_rms_rad, 1e-12);
  EXPECT_LE(fit.tau_low_s, fit.tau_s);
  EXPECT_GE(fit.tau_high_s, fit.tau_s);
  // The free fit finds the same model: b = 1 − a.
  ASSERT_TRUE(fit.free_fit.has_value());
  EXPECT_NEAR(fit.free_fit->a, fit.a, 1e-9);
  EXPECT_NEAR(fit.free_fit->b, 1.0 - fit.a, 1e-9);
}

// The 95 % interval must cover the true τ in about 95 % of independent noisy flights: ≥ 90 % (and ≤ 99 %, so that
// an interval far too wide fails as well as one too narrow, e.g. σ_a = s / Σx² instead of s / √Σx²).
TEST(FitAttitudeLagTest, IntervalCoversTrueTauInNinetyFivePercentOfRuns) {
  constexpr int kRuns = 200;
  const double tau_true_s = 0.05;
  int covered = 0;
  int free_b_consistent = 0;
  for (int run = 0; run < kRuns; ++run) {
    const std::vector<AttitudeTransition> data = LagData(tau_true_s, 60, 0.002, 1000 + run);
    const AttitudeLagFit fit = FitAttitudeLag(data, kPeriodS);
    if (fit.tau_low_s <= tau_true_s && tau_true_s <= fit.tau_high_s) ++covered;
    ASSERT_TRUE(fit.free_fit.has_value());
    if (std::abs(fit.free_fit->a + fit.free_fit->b - 1.0) < 3.0 * (fit.free_fit->a_std_error + fit.free_fit->b_std_error)) {
      ++free_b_consistent;
    }
  }
  const double coverage = static_cast<double>(covered) / kRuns;
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
  EXPECT_GE(free_b_consistent, 190);
}

TEST(FitAttitudeLagTest, DeltaMethodErrorMatchesTheIntervalForSmallNoise) {
  const AttitudeLagFit fit = FitAttitudeLag(LagData(0.08, 2000, 0.0005, 7), kPeriodS);
  EXPECT_NEAR(fit.tau_s, 0.08, 0.002);
  const double half = 0.5 * (fit.tau_high_s - fit.tau_low_s);
  EXPECT_NEAR(half, 1.96 * fit.tau_std_error_s, 0.05 * half);
}

TEST(FitAttitudeLagTest, NonFiniteTransitionsAreSkippedAndCounted) {
  std::vector<AttitudeTransition> data = LagData(0.05, 100, 0.0, 2);
  data[3].attitude_rad = std::numeric_limits<double>::quiet_NaN();
  data[10].commanded_rad = std::numeric_limits<double>::infinity();
  data[50].next_attitude_rad = -std::numeric_limits<double>::infinity();
  const AttitudeLagFit fit = FitAttitudeLag(data, kPeriodS);
  EXPECT_EQ(fit.samples, 97);
  EXPECT_EQ(fit.rejected_nonfinite, 3);
  EXPECT_NEAR(fit.tau_s, 0.05, 1e-9);
}

TEST(FitAttitudeLagTest, ThrowsOnTooFewFiniteSamples) {
  EXPECT_THROW(FitAttitudeLag(LagData(0.05, kMinAttitudeLagSamples - 1, 0.0, 3), kPeriodS), std::invalid_argument);
  std::vector<AttitudeTransition> data = LagData(0.05, kMinAttitudeLagSamples, 0.0, 3);
  EXPECT_NO_THROW(FitAttitudeLag(data, kPeriodS));
  data[0].attitude_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FitAttitudeLag(data, kPeriodS), std::invalid_argument);
  EXPECT_THROW(FitAttitudeLag({}, kPeriodS), std::invalid_argument);
}

TEST(FitAttitudeLagTest, ThrowsWhenTheAttitudeNeverMoves) {
  // θ_{k+1} = θ_k whatever the command: a = 1, no lag that converges.
  std::vector<AttitudeTransition> data;
  for (int k = 0; k < 50; ++k) data.push_back({0.1, 0.1 * std::sin(k), 0.1});
  EXPECT_THROW(FitAttitudeLag(data, kPeriodS), std::invalid_argument);
}

TEST(FitAttitudeLagTest, ThrowsOnANonPositivePole) {
  // θ_{k+1} − θ_c = −0.5 (θ_k − θ_c): an overshooting oscillation, a = −0.5.
  std::vector<AttitudeTransition> data;
  for (int k = 0; k < 50; ++k) {
    const double c = 0.1 * std::cos(k), theta = 0.05 * std::sin(3 * k);
    data.push_back({theta, c, c - 0.5 * (theta - c)});
  }
  EXPECT_THROW(FitAttitudeLag(data, kPeriodS), std::invalid_argument);
  // a = 0: the attitude reaches the command within one period.
  for (AttitudeTransition& s : data) s.next_attitude_rad = s.commanded_rad;
  EXPECT_THROW(FitAttitudeLag(data, kPeriodS), std::invalid_argument);
}

TEST(FitAttitudeLagTest, ThrowsWhenTheAttitudeAlwaysEqualsTheCommand) {
  std::vector<AttitudeTransition> data(20, AttitudeTransition{0.1, 0.1, 0.1});
  EXPECT_THROW(FitAttitudeLag(data, kPeriodS), std::invalid_argument);
}

TEST(FitAttitudeLagTest, ThrowsOnABadPeriod) {
  const std::vector<AttitudeTransition> data = LagData(0.05, 50, 0.0, 4);
  EXPECT_THROW(FitAttitudeLag(data, 0.0), std::invalid_argument);
  EXPECT_THROW(FitAttitudeLag(data, -0.02), std::invalid_argument);
  EXPECT_THROW(FitAttitudeLag(data, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(IdentifyAttitudeLagTest, PoolsBothAxesAndNamesTheFailingAxis) {
  const AttitudeLagIdentification id =
      IdentifyAttitudeLag(LagData(0.05, 300, 0.0, 5), LagData(0.05, 200, 0.0, 6), kPeriodS);
  EXPECT_NEAR(id.roll.tau_s, 0.05, 1e-9);
  EXPECT_NEAR(id.pitch.tau_s, 0.05, 1e-9);
  EXPECT_NEAR(id.pooled.tau_s, 0.05, 1e-9);
  EXPECT_EQ(id.pooled.samples, 500);
  try {
    IdentifyAttitudeLag(LagData(0.05, 300, 0.0, 5), LagData(0.05, 3, 0.0, 6), kPeriodS);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("pitch: ", 0), 0u) << e.what();
  }
}

TEST(StudentT975Test, MatchesTables) {
  // Quantiles t_{0.975, ν} from the standard tables.
  EXPECT_NEAR(StudentT975(5), 2.570582, 3e-4);
  EXPECT_NEAR(StudentT975(10), 2.228139, 1e-5);
  EXPECT_NEAR(StudentT975(30), 2.042272, 1e-6);
  EXPECT_NEAR(StudentT975(1e6), 1.959964, 1e-5);
  EXPECT_THROW(StudentT975(0.5), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::dynamics
