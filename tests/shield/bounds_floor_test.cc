// The verifier's floor and clip of the predictor's bounds: analytic cases, and by sampling that the result
// always contains the clipped input, lies in the envelope and is at least the floor wide (so W only grows).
#include "shield/bounds_floor.h"

#include <random>

#include <gtest/gtest.h>

namespace skyshield::shield {
namespace {

Eigen::VectorXd V(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

TEST(FloorAndClipBounds, AnalyticCases) {
  const Eigen::VectorXd env_lo = V({-1.0, -1.0, -1.0, -1.0}), env_hi = V({1.0, 1.0, 1.0, 2.0});
  Eigen::VectorXd lo, hi;
  // Zero width at 0.5 → 10 % of the width 2 = 0.2, centred; wider than the envelope → clipped; honest → kept;
  // zero width at the envelope's top edge (width 3 in the last component) → shifted inside.
  EXPECT_TRUE(FloorAndClipBounds(V({0.5, -5.0, -0.3, 2.0}), V({0.5, 5.0, 0.3, 2.0}), env_lo, env_hi, 0.1, &lo, &hi));
  EXPECT_DOUBLE_EQ(lo(0), 0.4);
  EXPECT_DOUBLE_EQ(hi(0), 0.6);
  EXPECT_DOUBLE_EQ(lo(1), -1.0);
  EXPECT_DOUBLE_EQ(hi(1), 1.0);
  EXPECT_DOUBLE_EQ(lo(2), -0.3);
  EXPECT_DOUBLE_EQ(hi(2), 0.3);
  EXPECT_DOUBLE_EQ(hi(3), 2.0);
  EXPECT_NEAR(lo(3), 1.7, 1e-15);
  EXPECT_FALSE(FloorAndClipBounds(V({-0.3, -0.3, -0.3, -0.3}), V({0.3, 0.3, 0.3, 0.3}), env_lo, env_hi, 0.1, &lo, &hi));
  // Fraction 0: only clips.
  EXPECT_FALSE(FloorAndClipBounds(V({0.5, 0.5, 0.5, 0.5}), V({0.5, 0.5, 0.5, 0.5}), env_lo, env_hi, 0.0, &lo, &hi));
}

TEST(FloorAndClipBounds, ByTheSampleTheResultContainsTheClippedInputAndIsAtLeastTheFloorWide) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0), f(0.0, 1.0);
  const Eigen::VectorXd env_lo = V({-1.0, -0.5, -0.002}), env_hi = V({1.0, 0.7, 0.002});
  Eigen::VectorXd lo, hi;
  for (int trial = 0; trial < 5000; ++trial) {
    Eigen::VectorXd a(3), b(3);
    for (int i = 0; i < 3; ++i) {
      const double x = u(rng), y = u(rng);
      a(i) = std::min(x, y) * (i == 2 ? 0.002 : 1.0);
      b(i) = std::max(x, y) * (i == 2 ? 0.002 : 1.0);
    }
    const double fraction = f(rng);
    FloorAndClipBounds(a, b, env_lo, env_hi, fraction, &lo, &hi);
    for (int i = 0; i < 3; ++i) {
      const double clipped_lo = std::clamp(a(i), env_lo(i), env_hi(i)), clipped_hi = std::clamp(b(i), env_lo(i), env_hi(i));
      EXPECT_LE(lo(i), clipped_lo + 1e-15) << trial;
      EXPECT_GE(hi(i), clipped_hi - 1e-15) << trial;
      EXPECT_GE(lo(i), env_lo(i)) << trial;
      EXPECT_LE(hi(i), env_hi(i)) << trial;
      EXPECT_GE(hi(i) - lo(i), fraction * (env_hi(i) - env_lo(i)) - 1e-12) << trial;
    }
  }
}

}  // namespace
}  // namespace skyshield::shield
