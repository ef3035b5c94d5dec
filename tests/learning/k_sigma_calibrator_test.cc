#include "learning/k_sigma_calibrator.h"

#include <random>

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

KSigmaCalibrationConfig Config(double target, int window, int min_samples) {
  KSigmaCalibrationConfig c;
  c.target_coverage = target;
  c.window = window;
  c.min_samples = min_samples;
  return c;
}

TEST(KSigmaCalibratorTest, GaussianResidualsGiveTheNormalQuantile) {
  // |z| <= 2.576 with probability 0.99 for z ~ N(0, 1).
  KSigmaCalibrator cal(Config(0.99, 20000, 100), 3.0);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) cal.Record(2.0 + 0.5 * normal(rng), 2.0, 0.5);
  EXPECT_NEAR(cal.k(), 2.576, 0.08);
}

TEST(KSigmaCalibratorTest, WindowShareAtOrAboveTarget) {
  KSigmaCalibrator cal(Config(0.9, 50, 10), 3.0);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uni(-4.0, 4.0);
  std::vector<double> scores;
  for (int i = 0; i < 300; ++i) {
    const double w = uni(rng);
    cal.Record(w, 0.0, 1.0);
    scores.push_back(std::abs(w));
    if (i + 1 >= 10) {
      const int n = std::min<int>(50, i + 1);
      int inside = 0;
      for (int j = i + 1 - n; j <= i; ++j) inside += scores[j] <= cal.k() ? 1 : 0;
      ASSERT_GE(static_cast<double>(inside) / n, 0.9) << i;
    }
  }
  EXPECT_EQ(cal.window_size(), 50);
}

TEST(KSigmaCalibratorTest, FallbackUntilMinSamplesAndClampToRange) {
  // target 0.5: with n = 5 scores the conformal rank ⌈0.5 · 6⌉ = 3 <= n.
  KSigmaCalibrationConfig c = Config(0.5, 10, 5);
  c.k_min = 1.5;
  c.k_max = 4.0;
  KSigmaCalibrator cal(c, 3.0);
  for (int i = 0; i < 4; ++i) cal.Record(0.0, 0.0, 1.0);
  EXPECT_EQ(cal.k(), 3.0);
  cal.Record(0.0, 0.0, 1.0);
  EXPECT_EQ(cal.k(), 1.5);  // all scores 0, clamped up to k_min
  for (int i = 0; i < 10; ++i) cal.Record(1.0, 0.0, 0.0);  // σ = 0 and a miss: score +∞
  EXPECT_EQ(cal.k(), 4.0);
  // target 0.9 with 5 scores: rank ⌈0.9 · 6⌉ = 6 > 5, so k_max.
  KSigmaCalibrationConfig strict = Config(0.9, 10, 5);
  strict.k_max = 7.0;
  KSigmaCalibrator few(strict, 3.0);
  for (int i = 0; i < 5; ++i) few.Record(0.1, 0.0, 1.0);
  EXPECT_EQ(few.k(), 7.0);
}

TEST(KSigmaCalibratorTest, ThrowsOnBadArguments) {
  EXPECT_THROW(KSigmaCalibrator(Config(1.5, 10, 5), 3.0), std::invalid_argument);
  EXPECT_THROW(KSigmaCalibrator(Config(0.9, 10, 5), 0.0), std::invalid_argument);
  KSigmaCalibrator cal(Config(0.9, 10, 5), 3.0);
  EXPECT_THROW(cal.Record(NAN, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(cal.Record(0.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_EQ(cal.window_size(), 0);
}

}  // namespace
}  // namespace skyshield::learning
