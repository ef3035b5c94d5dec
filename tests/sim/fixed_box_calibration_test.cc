#include "sim/fixed_box_calibration.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace skyshield::sim {
namespace {

using Segments = std::vector<std::vector<dynamics::State>>;

/// i.i.d. w_t,i ~ U[−1, 1]: a window of N steps lies in [−s, s]⁶ with probability s^(6N).
Segments UniformSegments(int segments, int length, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Segments out(static_cast<std::size_t>(segments));
  for (auto& segment : out) {
    for (int t = 0; t < length; ++t) {
      dynamics::State w;
      for (int i = 0; i < 6; ++i) w(i) = u(rng);
      segment.push_back(w);
    }
  }
  return out;
}

TEST(FixedBoxCalibrationTest, UniformSamplesGiveTheAnalyticFactor) {
  const int N = 2;
  const double target = 0.5;
  const FixedBoxCalibration c = FitFixedBoxToWindowValidity(UniformSegments(40, 5000, 7), N, target);
  // P(window inside) = s^(6N) = target  ⇒  s = target^(1/(6N)) ≈ 0.9439; q ≈ 1.
  const double analytic = std::pow(target, 1.0 / (6.0 * N));
  EXPECT_NEAR(c.scale_factor, analytic, 2e-3);
  EXPECT_NEAR(c.scale.minCoeff(), 1.0, 1e-3);
  // A value misses with probability 1 − s.
  EXPECT_NEAR(c.value_miss_rate, 1.0 - analytic, 2e-3);
  EXPECT_EQ(c.windows, 40 * (5000 - N + 1));
  EXPECT_EQ(c.samples, 40 * 5000);
  EXPECT_TRUE(((c.box.lower + c.box.upper).array().abs() < 1e-15).all());
}

TEST(FixedBoxCalibrationTest, ReachesTheTargetAndAFivePercentSmallerBoxDoesNot) {
  const Segments segments = UniformSegments(10, 2000, 11);
  for (const int N : {1, 5, 20}) {
    for (const double target : {0.9, 0.99, 0.999}) {
      const FixedBoxCalibration c = FitFixedBoxToWindowValidity(segments, N, target);
      EXPECT_GE(c.window_validity, target) << N << " " << target;
      EXPECT_GE(MeasureWindowValidityOfBox(segments, N, c.box.lower, c.box.upper).validity, target);
      const dynamics::State smaller = 0.95 * c.box.upper;
      EXPECT_LT(MeasureWindowValidityOfBox(segments, N, -smaller, smaller).validity, target) << N << " " << target;
      EXPECT_LE(c.scale_factor, 1.0);
    }
  }
}

TEST(FixedBoxCalibrationTest, TargetOneHoldsEverySample) {
  const Segments segments = UniformSegments(3, 100, 3);
  const FixedBoxCalibration c = FitFixedBoxToWindowValidity(segments, 4, 1.0);
  EXPECT_DOUBLE_EQ(c.window_validity, 1.0);
  EXPECT_EQ(c.value_miss_rate, 0.0);
  EXPECT_TRUE(c.box.upper.isApprox(c.scale));
}

TEST(FixedBoxCalibrationTest, WindowsDoNotCrossSegments) {
  // One outlier per segment at its end: with N = 2 each segment of 3 has 2 windows, one of them outside.
  dynamics::State small = dynamics::State::Constant(0.1);
  dynamics::State big = dynamics::State::Constant(1.0);
  const Segments segments = {{small, small, big}, {small, small, big}, {small}};
  const WindowValidityOfBox v = MeasureWindowValidityOfBox(segments, 2, -small, small);
  EXPECT_EQ(v.windows, 4);
  EXPECT_DOUBLE_EQ(v.validity, 0.5);
  const FixedBoxCalibration c = FitFixedBoxToWindowValidity(segments, 2, 0.5);
  EXPECT_DOUBLE_EQ(c.scale_factor, 0.1);
  EXPECT_DOUBLE_EQ(c.window_validity, 0.5);
}

TEST(FixedBoxCalibrationTest, ZeroDimensionsStayZero) {
  Segments segments = UniformSegments(2, 200, 5);
  for (auto& segment : segments) {
    for (auto& w : segment) w(2) = 0.0;
  }
  const FixedBoxCalibration c = FitFixedBoxToWindowValidity(segments, 3, 0.9);
  EXPECT_EQ(c.box.upper(2), 0.0);
  EXPECT_GE(c.window_validity, 0.9);
}

TEST(FixedBoxCalibrationTest, BadArgumentsThrow) {
  const Segments segments = UniformSegments(1, 10, 1);
  EXPECT_THROW(FitFixedBoxToWindowValidity(segments, 0, 0.99), std::invalid_argument);
  EXPECT_THROW(FitFixedBoxToWindowValidity(segments, 3, 0.0), std::invalid_argument);
  EXPECT_THROW(FitFixedBoxToWindowValidity(segments, 3, 1.5), std::invalid_argument);
  EXPECT_THROW(FitFixedBoxToWindowValidity(segments, 11, 0.99), std::invalid_argument);
  Segments bad = segments;
  bad[0][4](1) = std::nan("");
  EXPECT_THROW(FitFixedBoxToWindowValidity(bad, 3, 0.99), std::invalid_argument);
  EXPECT_THROW(CalibrateFixedBox(FlightSetup{}, {}, 3, 0.99), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::sim
