#include "zonotope/order_reduction.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(OrderReductionTest, NoReductionBelowTheOrder) {
  std::mt19937 rng(3);
  const Zonotope z = testing::RandomZonotope(rng, 3, 6);
  const Zonotope r = ReduceOrderGirard(z, 2.0);
  EXPECT_EQ(r.generators(), z.generators());
  EXPECT_EQ(ReduceOrderGirard(z, std::numeric_limits<double>::infinity()).num_generators(), 6);
}

TEST(OrderReductionTest, OrderOneIsTheIntervalHull) {
  std::mt19937 rng(4);
  const Zonotope z = testing::RandomZonotope(rng, 3, 10);
  const Zonotope r = ReduceOrderGirard(z, 1.0);
  EXPECT_EQ(r.num_generators(), 3);
  EXPECT_TRUE(r.IntervalHull().lower().isApprox(z.IntervalHull().lower(), 1e-14));
  EXPECT_TRUE(r.IntervalHull().upper().isApprox(z.IntervalHull().upper(), 1e-14));
}

TEST(OrderReductionTest, KeepsTheLeastBoxLikeGenerators) {
  // Axis-aligned generators (‖g‖_1 − ‖g‖_∞ = 0) are boxed first, the diagonal one is kept.
  MatrixXd G(2, 5);
  G << 1, 0, 2, 0, 3, 0, 1, 0, 2, 3;
  const Zonotope r = ReduceOrderGirard(Zonotope(VectorXd::Zero(2), G), 1.5);
  ASSERT_EQ(r.num_generators(), 3);
  EXPECT_EQ(r.generators().col(0), Eigen::Vector2d(3, 3));
  EXPECT_EQ(r.generators().col(1), Eigen::Vector2d(3, 0));
  EXPECT_EQ(r.generators().col(2), Eigen::Vector2d(0, 3));
}

// Girard reduction over-approximates: h_red(d) ≥ h(d) in every direction, and the count is bounded.
TEST(OrderReductionTest, EnclosesTheOriginalInRandomDirections) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    const int g = trial % 40;
    const double max_order = 1.0 + (trial % 7) * 0.5;
    const Zonotope z = testing::RandomZonotope(rng, n, g);
    const Zonotope r = ReduceOrderGirard(z, max_order);
    EXPECT_LE(r.num_generators(), static_cast<int>(std::floor(max_order * n)));
    EXPECT_LE(r.num_generators(), std::max(g, 0));
    EXPECT_EQ(r.center(), z.center());
    for (int s = 0; s < 100; ++s) {
      const VectorXd d = testing::RandomVector(rng, n);
      EXPECT_GE(r.SupportFunction(d), z.SupportFunction(d) - 1e-12);
    }
  }
}

TEST(OrderReductionTest, ThrowsOnBadOrder) {
  const Zonotope z = Zonotope::FromPoint(VectorXd::Zero(2));
  EXPECT_THROW(ReduceOrderGirard(z, 0.5), std::invalid_argument);
  EXPECT_THROW(ReduceOrderGirard(z, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
