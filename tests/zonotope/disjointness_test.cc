#include "zonotope/disjointness.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util.h"
#include "zonotope/containment.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

ConvexPrism RandomPrism(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector2d> points;
  const Vector2d center(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0);
  const int count = 3 + static_cast<int>(u(rng) * 6);
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * u(rng);
    const double radius = 0.3 + u(rng);
    points.push_back(center + radius * Vector2d(std::cos(angle), std::sin(angle)));
  }
  std::vector<Vector2d> hull = testing::ConvexHull2D(points);
  while (hull.size() < 3) {
    hull = testing::ConvexHull2D({center, center + Vector2d(1, 0), center + Vector2d(0, 1)});
  }
  const double z0 = 2.0 * u(rng) - 1.0;
  return ConvexPrism(hull, z0, z0 + 0.2 + u(rng));
}

double PrismViolation(const ConvexPrism& prism, const Vector3d& p) {
  double v = std::max(prism.z_min_m() - p.z(), p.z() - prism.z_max_m());
  for (std::size_t e = 0; e < prism.edge_normals().size(); ++e) {
    v = std::max(v, prism.edge_normals()[e].dot(p.head<2>()) - prism.edge_offsets()[e]);
  }
  return v;
}

// The direction must separate: max over A of n·x below min over the prism of n·x.
void ExpectSeparates(const DisjointnessResult& r, double h_a, const ConvexPrism& prism) {
  ASSERT_TRUE(r.separating_direction.has_value());
  const Vector3d n = *r.separating_direction;
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_LT(h_a, -prism.SupportFunction(-n));
}

// SAT against the LP feasibility of Z ∩ P (FindCommonPoint) and sampled points of Z, including flat Z.
TEST(DisjointnessTest, ZonotopeAgreesWithLpFeasibility) {
  std::mt19937 rng(404);
  int disjoint = 0;
  int touching = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int g = trial % 6;
    Zonotope z = testing::RandomZonotope(rng, 3, g, 0.9, 0.4);
    if (trial % 7 == 3 && g >= 2) {
      // Flat: every generator in one plane.
      MatrixXd G = z.generators();
      for (int j = 2; j < g; ++j) G.col(j) = 0.3 * G.col(0) - 0.7 * G.col(1);
      z = Zonotope(z.center(), G);
    }
    const ConvexPrism prism = RandomPrism(rng);
    const DisjointnessResult r = AreDisjoint(z, prism);
    const auto common = FindCommonPoint(z, prism);
    if (r.disjoint) {
      ++disjoint;
      ExpectSeparates(r, z.SupportFunction(*r.separating_direction), prism);
      EXPECT_FALSE(r.common_point.has_value());
      EXPECT_FALSE(common.has_value()) << "trial " << trial;
      for (const VectorXd& v : testing::CubeVertexImages(z)) EXPECT_FALSE(prism.Contains(v));
      for (int s = 0; s < 20; ++s) EXPECT_FALSE(prism.Contains(testing::RandomPoint(rng, z)));
    } else {
      ++touching;
      EXPECT_FALSE(r.separating_direction.has_value());
      ASSERT_TRUE(common.has_value()) << "trial " << trial;
      EXPECT_LE(PrismViolation(prism, *common), 1e-9);
      EXPECT_TRUE(ContainsPoint(z, *common, 1e-9));
      if (r.common_point) {
        EXPECT_TRUE(prism.Contains(*r.common_point));
        EXPECT_TRUE(ContainsPoint(z, *r.common_point, 1e-9));
      }
    }
  }
  EXPECT_GT(disjoint, 300);
  EXPECT_GT(touching, 300);
}

TEST(DisjointnessTest, BoxAgreesWithZonotopePathAndGivesCommonPoints) {
  std::mt19937 rng(505);
  int disjoint = 0;
  int touching = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const VectorXd c = testing::RandomVector(rng, 3, 0.8);
    VectorXd r = testing::RandomVector(rng, 3, 0.4).cwiseAbs();
    if (trial % 10 == 0) r[trial % 3] = 0.0;  // Flat boxes too.
    const Box box = Box::FromCenterRadius(c, r);
    const ConvexPrism prism = RandomPrism(rng);
    const DisjointnessResult fast = AreDisjoint(box, prism);
    const DisjointnessResult general = AreDisjoint(Zonotope::FromBox(box), prism);
    ASSERT_EQ(fast.disjoint, general.disjoint) << "trial " << trial;
    if (fast.disjoint) {
      ++disjoint;
      const Vector3d n = *fast.separating_direction;
      ExpectSeparates(fast, n.dot(c) + n.cwiseAbs().dot(r), prism);
    } else {
      ++touching;
      ASSERT_TRUE(fast.common_point.has_value()) << "trial " << trial;
      EXPECT_TRUE(prism.Contains(*fast.common_point));
      EXPECT_TRUE(box.Contains(*fast.common_point));
    }
  }
  EXPECT_GT(disjoint, 300);
  EXPECT_GT(touching, 200);
}

TEST(DisjointnessTest, AnalyticTouchingFailsClosed) {
  const ConvexPrism square({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.0, 1.0);
  // Touching the face x = 1, and 1e-6 away.
  const Box touching(Vector3d(1.0, 0.2, 0.2), Vector3d(2.0, 0.4, 0.4));
  EXPECT_FALSE(AreDisjoint(touching, square).disjoint);
  EXPECT_FALSE(AreDisjoint(Zonotope::FromBox(touching), square).disjoint);
  const Box apart(Vector3d(1.0 + 1e-6, 0.2, 0.2), Vector3d(2.0, 0.4, 0.4));
  const DisjointnessResult r = AreDisjoint(apart, square);
  EXPECT_TRUE(r.disjoint);
  EXPECT_TRUE(r.separating_direction->isApprox(Vector3d(-1, 0, 0)));
  EXPECT_FALSE(AreDisjoint(apart, square, 1e-5).disjoint);
  // A diagonal segment passing over the corner of the square (only an edge × edge axis separates).
  const Zonotope segment(Vector3d(1.2, 1.2, 0.5), Vector3d(0.5, -0.5, 0.0));
  EXPECT_TRUE(AreDisjoint(segment, square).disjoint);
  const Zonotope crossing(Vector3d(0.9, 0.9, 0.5), Vector3d(0.5, -0.5, 0.0));
  EXPECT_FALSE(AreDisjoint(crossing, square).disjoint);
  // Above the ceiling.
  EXPECT_TRUE(AreDisjoint(Zonotope::FromPoint(Vector3d(0.5, 0.5, 1.5)), square).disjoint);
  const DisjointnessResult inside = AreDisjoint(Zonotope::FromPoint(Vector3d(0.5, 0.5, 0.5)), square);
  EXPECT_FALSE(inside.disjoint);
  ASSERT_TRUE(inside.common_point.has_value());
}

TEST(DisjointnessTest, ThrowsOnBadArguments) {
  const ConvexPrism square({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.0, 1.0);
  EXPECT_THROW(AreDisjoint(Zonotope::FromPoint(Vector2d(0, 0)), square), std::invalid_argument);
  EXPECT_THROW(AreDisjoint(Zonotope::FromPoint(Vector3d(0, 0, 0)), square, -1.0), std::invalid_argument);
  EXPECT_THROW(AreDisjoint(Box(Vector2d(0, 0), Vector2d(1, 1)), square), std::invalid_argument);
  EXPECT_THROW(AreDisjoint(Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)), square, std::nan("")), std::invalid_argument);
  EXPECT_THROW(FindCommonPoint(Zonotope::FromPoint(Vector2d(0, 0)), square), std::invalid_argument);
  EXPECT_THROW(FindCommonPoint(Zonotope::FromPoint(Vector3d(0, 0, 0)), square, -1.0), std::invalid_argument);
}

TEST(DisjointnessTest, CornersAgreeWithTheBoxOverload) {
  std::mt19937 rng(506);
  for (int trial = 0; trial < 1000; ++trial) {
    const VectorXd c = testing::RandomVector(rng, 3, 0.8);
    VectorXd r = testing::RandomVector(rng, 3, 0.4).cwiseAbs();
    if (trial % 10 == 0) r[trial % 3] = 0.0;
    const Box box = Box::FromCenterRadius(c, r);
    const ConvexPrism prism = RandomPrism(rng);
    const DisjointnessResult from_box = AreDisjoint(box, prism);
    const DisjointnessResult from_corners = AreDisjoint(Vector3d(box.lower()), Vector3d(box.upper()), prism);
    ASSERT_EQ(from_box.disjoint, from_corners.disjoint) << "trial " << trial;
    ASSERT_EQ(from_box.separating_direction, from_corners.separating_direction) << "trial " << trial;
    ASSERT_EQ(from_box.common_point, from_corners.common_point) << "trial " << trial;
  }
}

TEST(DisjointnessTest, CornersThrowOnBadArguments) {
  const ConvexPrism prism({{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}, 0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AreDisjoint(Vector3d(1, 0, 0), Vector3d(0, 1, 1), prism), std::invalid_argument);
  EXPECT_THROW(AreDisjoint(Vector3d(nan, 0, 0), Vector3d(1, 1, 1), prism), std::invalid_argument);
  EXPECT_THROW(AreDisjoint(Vector3d(0, 0, 0), Vector3d(1, 1, 1), prism, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
