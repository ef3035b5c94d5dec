#include "zonotope/zonotope.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using testing::RandomPoint;
using testing::RandomVector;
using testing::RandomZonotope;

TEST(ZonotopeTest, FromPointAndFromBox) {
  const Zonotope p = Zonotope::FromPoint(Vector2d(1.0, 2.0));
  EXPECT_EQ(p.num_generators(), 0);
  EXPECT_EQ(p.IntervalHull().lower(), Vector2d(1.0, 2.0));
  const Zonotope b = Zonotope::FromBox(Box(Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(2, 1, 6)));
  EXPECT_EQ(b.dimension(), 3);
  ASSERT_EQ(b.num_generators(), 2);  // The flat coordinate has no generator.
  EXPECT_EQ(b.center(), Eigen::Vector3d(1, 1, 4));
  EXPECT_EQ(b.generators().col(0), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(b.generators().col(1), Eigen::Vector3d(0, 0, 2));
  EXPECT_DOUBLE_EQ(b.order(), 2.0 / 3.0);
}

TEST(ZonotopeTest, AnalyticSquare) {
  // The unit square rotated by 45°: generators (1, 1) and (1, −1), centre (1, 0).
  MatrixXd G(2, 2);
  G << 1, 1, 1, -1;
  const Zonotope z(Vector2d(1.0, 0.0), G);
  EXPECT_DOUBLE_EQ(z.SupportFunction(Vector2d(1.0, 0.0)), 3.0);
  EXPECT_DOUBLE_EQ(z.SupportFunction(Vector2d(1.0, 1.0)), 1.0 + 2.0);
  EXPECT_EQ(z.SupportPoint(Vector2d(1.0, 0.0)), Vector2d(3.0, 0.0));
  const Box hull = z.IntervalHull();
  EXPECT_EQ(hull.lower(), Vector2d(-1.0, -2.0));
  EXPECT_EQ(hull.upper(), Vector2d(3.0, 2.0));
  MatrixXd M(1, 2);
  M << 2.0, 0.0;
  const Zonotope m = z.LinearMap(M);
  EXPECT_EQ(m.dimension(), 1);
  EXPECT_DOUBLE_EQ(m.SupportFunction(VectorXd::Ones(1)), 6.0);
  const Zonotope t = z.Translate(Vector2d(0.0, 5.0));
  EXPECT_EQ(t.center(), Vector2d(1.0, 5.0));
  const Zonotope s = z.MinkowskiSum(Zonotope::FromBox(Box(Vector2d(-1, -1), Vector2d(1, 1))));
  EXPECT_EQ(s.num_generators(), 4);
  EXPECT_DOUBLE_EQ(s.SupportFunction(Vector2d(1.0, 0.0)), 4.0);
  const Zonotope p = z.Project({1});
  EXPECT_EQ(p.center(), VectorXd::Zero(1));
  EXPECT_DOUBLE_EQ(p.SupportFunction(VectorXd::Ones(1)), 2.0);
}

// Sampling: points c + G ξ (ξ in the cube) lie in the interval hull and below every support plane; support points
// attain h; the operations commute with sampling (M(c + Gξ) is a point of MZ with the same ξ).
TEST(ZonotopeTest, SamplingAgreesWithSupportFunctionAndHull) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5;
    const Zonotope z = RandomZonotope(rng, n, trial % 9);
    const Box hull = z.IntervalHull();
    for (int s = 0; s < 20; ++s) {
      const VectorXd xi = testing::RandomXi(rng, z.num_generators());
      const VectorXd p = z.center() + z.generators() * xi;
      EXPECT_TRUE(hull.Contains(p, 1e-12));
      const VectorXd d = RandomVector(rng, n);
      EXPECT_LE(d.dot(p), z.SupportFunction(d) + 1e-12);
      const VectorXd x = z.SupportPoint(d);
      EXPECT_NEAR(d.dot(x), z.SupportFunction(d), 1e-12);
      // x is a point of z: its ξ is a sign vector.
      EXPECT_TRUE(hull.Contains(x, 1e-12));
      const MatrixXd M = testing::RandomMatrix(rng, 3, n);
      const Zonotope mz = z.LinearMap(M);
      const VectorXd mp = M * p;
      const VectorXd e = RandomVector(rng, 3);
      EXPECT_LE(e.dot(mp), mz.SupportFunction(e) + 1e-12);
      const Zonotope other = RandomZonotope(rng, n, 3);
      const VectorXd q = RandomPoint(rng, other);
      const Zonotope sum = z.MinkowskiSum(other);
      EXPECT_LE(d.dot(p + q), sum.SupportFunction(d) + 1e-12);
      // h_{Z ⊕ Y} = h_Z + h_Y exactly (up to rounding).
      EXPECT_NEAR(sum.SupportFunction(d), z.SupportFunction(d) + other.SupportFunction(d), 1e-12);
    }
    // The interval hull is tight: h along ±e_i equals the hull's faces.
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(z.SupportFunction(VectorXd::Unit(n, i)), hull.upper()[i], 1e-12);
      EXPECT_NEAR(-z.SupportFunction(-VectorXd::Unit(n, i)), hull.lower()[i], 1e-12);
    }
  }
}

TEST(ZonotopeTest, ThrowsOnBadArguments) {
  const double nan = std::nan("");
  EXPECT_THROW(Zonotope(VectorXd(0), MatrixXd(0, 0)), std::invalid_argument);           // empty
  EXPECT_THROW(Zonotope(VectorXd::Zero(2), MatrixXd::Zero(3, 1)), std::invalid_argument);  // rows != size
  EXPECT_THROW(Zonotope(Vector2d(nan, 0.0), MatrixXd::Zero(2, 1)), std::invalid_argument);  // non-finite c
  MatrixXd G = MatrixXd::Zero(2, 1);
  G(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Zonotope(VectorXd::Zero(2), G), std::invalid_argument);  // non-finite G
  EXPECT_THROW(Zonotope::FromPoint(VectorXd(0)), std::invalid_argument);
  const Zonotope z(Vector2d(0.0, 0.0), MatrixXd::Identity(2, 2));
  EXPECT_THROW(z.LinearMap(MatrixXd::Identity(3, 3)), std::invalid_argument);  // cols != dim
  EXPECT_THROW(z.LinearMap(MatrixXd(0, 2)), std::invalid_argument);            // no rows
  EXPECT_THROW(z.LinearMap(MatrixXd::Constant(2, 2, nan)), std::invalid_argument);
  EXPECT_THROW(z.Translate(VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(z.Translate(Vector2d(nan, 0.0)), std::invalid_argument);
  EXPECT_THROW(z.MinkowskiSum(Zonotope::FromPoint(VectorXd::Zero(3))), std::invalid_argument);
  EXPECT_THROW(z.Project({}), std::invalid_argument);
  EXPECT_THROW(z.Project({0, 2}), std::invalid_argument);
  EXPECT_THROW(z.Project({-1}), std::invalid_argument);
  EXPECT_THROW(z.SupportFunction(VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(z.SupportFunction(Vector2d(nan, 1.0)), std::invalid_argument);
  EXPECT_THROW(z.SupportPoint(VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(z.SupportPoint(Vector2d(nan, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
