#include "sim/disturbance_envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace skyshield::sim {
namespace {

dynamics::State W(double a, double b, double c, double d, double e, double f) {
  return (dynamics::State() << a, b, c, d, e, f).finished();
}

TEST(EnvelopeFromSamplesTest, IsPlusMinusMarginTimesTheLargestMagnitude) {
  const std::vector<dynamics::State> samples = {W(0.001, -0.002, 0.0, 0.01, -0.03, 0.002),
                                                W(-0.0015, 0.001, 0.0005, -0.02, 0.01, 0.0)};
  const DisturbanceEnvelope e = EnvelopeFromSamples(samples, 1.25);
  const dynamics::State expected = 1.25 * W(0.0015, 0.002, 0.0005, 0.02, 0.03, 0.002);
  EXPECT_LT((e.upper - expected).norm(), 1e-15);
  EXPECT_LT((e.lower + expected).norm(), 1e-15);
  for (const auto& w : samples) EXPECT_TRUE(e.Contains(w));
  EXPECT_FALSE(e.Contains(W(0, 0, 0, 0, 0.0376, 0)));
}

TEST(EnvelopeFromSamplesTest, ThrowsOnBadInput) {
  EXPECT_THROW(EnvelopeFromSamples({}, 1.25), std::invalid_argument);
  EXPECT_THROW(EnvelopeFromSamples({W(0, 0, 0, 0, 0, 0)}, 0.9), std::invalid_argument);
  EXPECT_THROW(EnvelopeFromSamples({W(0, 0, 0, 0, 0, 0)}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(EnvelopeFromSamples({W(0, 0, std::nan(""), 0, 0, 0)}, 1.25), std::invalid_argument);
}

TEST(DisturbanceEnvelopeTest, ValidateThrowsOnCrossedOrNonFiniteBounds) {
  DisturbanceEnvelope e;
  e.lower = W(-1, -1, -1, -1, -1, -1);
  e.upper = -e.lower;
  EXPECT_NO_THROW(e.Validate());
  e.upper(4) = -2.0;
  EXPECT_THROW(e.Validate(), std::invalid_argument);
  e.upper(4) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(e.Validate(), std::invalid_argument);
}

TEST(EnvelopeCheckTest, CountsStepsAndDimensionsOutside) {
  DisturbanceEnvelope e;
  e.upper = W(1, 1, 1, 1, 1, 1);
  e.lower = -e.upper;
  EnvelopeCheck check;
  check.Add(e, W(0.5, 0, 0, 0, 0, 0));
  check.Add(e, W(0, 0, 0, 1.5, -2.0, 0));        // two dimensions out, one step
  check.Add(e, W(0, 0, 0, 0, 0, std::nan("")));  // non-finite counts as outside
  check.Add(e, W(0, 0, 0, 0, -1.0, 0));          // on the boundary: inside
  EXPECT_EQ(check.steps(), 4);
  EXPECT_EQ(check.outside_steps(), 2);
  EXPECT_DOUBLE_EQ(check.OutsideFraction(), 0.5);
  EXPECT_EQ(check.outside_per_dimension()[3], 1);
  EXPECT_EQ(check.outside_per_dimension()[4], 1);
  EXPECT_EQ(check.outside_per_dimension()[5], 1);
  EXPECT_DOUBLE_EQ(check.OutsideFractionPerDimension()[4], 0.25);
  EXPECT_DOUBLE_EQ(check.largest_ratio()[4], 2.0);
  EXPECT_DOUBLE_EQ(check.largest_ratio()[0], 0.5);
  EnvelopeCheck other;
  other.Add(e, W(0, 0, 0, 0, 0, 0));
  check.Merge(other);
  EXPECT_EQ(check.steps(), 5);
  EXPECT_EQ(check.outside_steps(), 2);
  EXPECT_EQ(EnvelopeCheck().OutsideFraction(), 0.0);
}

}  // namespace
}  // namespace skyshield::sim
