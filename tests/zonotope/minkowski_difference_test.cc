#include "zonotope/minkowski_difference.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

TEST(MinkowskiDifferenceTest, Analytic) {
  MatrixXd G(2, 2);
  G << 1, 1, 0.5, -0.5;
  // r = (2, 1); c = (1, 0).
  const auto d = BoxMinusZonotope(Box(Vector2d(-5, -2), Vector2d(5, 2)), Zonotope(Vector2d(1, 0), G));
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->lower(), Vector2d(-5 - 1 + 2, -2 - 0 + 1));
  EXPECT_EQ(d->upper(), Vector2d(5 - 1 - 2, 2 - 0 - 1));
  EXPECT_FALSE(BoxMinusZonotope(Box(Vector2d(-5, -0.9), Vector2d(5, 0.9)), Zonotope(Vector2d(1, 0), G)).has_value());
  // Exactly fitting: a single point.
  const auto p = BoxMinusZonotope(Box(Vector2d(-2, -1), Vector2d(2, 1)), Zonotope(Vector2d(0, 0), G));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->radius(), Vector2d(0, 0));
}

// Soundness: x + z ∈ box for x in the result and z ∈ Z (random and cube vertices). Maximality: a point just
// outside the result has x + z ∉ box for some vertex z of Z.
TEST(MinkowskiDifferenceTest, SoundAndMaximal) {
  std::mt19937 rng(11);
  int nonempty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 4;
    const int g = trial % 7;
    const Zonotope z = testing::RandomZonotope(rng, n, g, 0.5, 0.3);
    const VectorXd c = testing::RandomVector(rng, n);
    const VectorXd r = (testing::RandomVector(rng, n).cwiseAbs().array() + 0.2).matrix() * 2.0;
    const Box box = Box::FromCenterRadius(c, r);
    const auto result = BoxMinusZonotope(box, z);
    const std::vector<VectorXd> vertices = testing::CubeVertexImages(z);
    if (!result) {
      // Empty: some coordinate has 2 Σ|g| > width; then no x works, e.g. the extreme vertices are too far apart.
      const VectorXd spread = z.generators().cwiseAbs().rowwise().sum();
      EXPECT_TRUE(((2.0 * spread).array() > (box.upper() - box.lower()).array()).any());
      continue;
    }
    ++nonempty;
    for (int s = 0; s < 20; ++s) {
      const VectorXd x = result->center() + result->radius().cwiseProduct(testing::RandomXi(rng, n));
      for (const VectorXd& v : vertices) EXPECT_TRUE(box.Contains(x + v, 1e-12));
      for (int q = 0; q < 5; ++q) EXPECT_TRUE(box.Contains(x + testing::RandomPoint(rng, z), 1e-12));
    }
    for (int i = 0; i < n; ++i) {
      for (double side : {-1.0, 1.0}) {
        VectorXd x = result->center();
        x[i] = (side > 0 ? result->upper()[i] : result->lower()[i]) + side * 1e-6;
        bool some_vertex_outside = false;
        for (const VectorXd& v : vertices) some_vertex_outside |= !box.Contains(x + v);
        EXPECT_TRUE(some_vertex_outside) << "trial " << trial << " coordinate " << i;
      }
    }
  }
  EXPECT_GT(nonempty, 100);
}

TEST(MinkowskiDifferenceTest, ThrowsOnDimensionMismatch) {
  EXPECT_THROW(BoxMinusZonotope(Box(Vector2d(0, 0), Vector2d(1, 1)), Zonotope::FromPoint(VectorXd::Zero(3))),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
