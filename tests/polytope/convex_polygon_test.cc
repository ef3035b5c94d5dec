#include "polytope/convex_polygon.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "polytope/h_polytope.h"

namespace skyshield::polytope {
namespace {

double SupportOf(const ConvexPolygon& P, const Eigen::Vector2d& n) {
  double best = -INFINITY;
  for (int i = 0; i < P.num_edges(); ++i) best = std::max(best, n.dot(P.vertex(i)));
  return best;
}

double SupportOf(const VertexEnumeration& ve, const Eigen::Vector2d& n) { return (n.transpose() * ve.vertices).maxCoeff(); }

TEST(ConvexPolygon, BoxVerticesAndOffsets) {
  ConvexPolygon P(8, 0.0);
  ASSERT_TRUE(P.SetBox(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.5, 2.0)));
  EXPECT_EQ(P.num_edges(), 4);
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(1.0, 0.0)), 1.5, 1e-15);
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(0.0, -1.0)), 2.0, 1e-15);
  EXPECT_FALSE(P.SetBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, 1.0)));  // flat: not a polygon
  EXPECT_TRUE(P.empty());
}

TEST(ConvexPolygon, ErosionToEmptyAndTranslate) {
  ConvexPolygon P(8, 0.0);
  ASSERT_TRUE(P.SetBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 1.0)));
  EXPECT_TRUE(P.ErodeByBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.5, 0.9)));
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(0.0, 1.0)), 0.1, 1e-15);
  P.Translate(Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(1.0, 0.0)), 1.5, 1e-15);
  EXPECT_NEAR(P.offset(0), 1.5, 1e-15);
  EXPECT_FALSE(P.ErodeByBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, 0.2)));
  EXPECT_TRUE(P.empty());
  EXPECT_FALSE(P.AddSymmetricSegment(Eigen::Vector2d::Ones()));
  EXPECT_FALSE(P.PreimageUnderLinearMap(Eigen::Matrix2d::Identity()));
  EXPECT_FALSE(P.ComputeVertices());
}

TEST(ConvexPolygon, ReflectionKeepsCounterClockwiseOrder) {
  ConvexPolygon P(8, 0.0);
  ASSERT_TRUE(P.SetBox(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 0.5)));
  Eigen::Matrix2d flip;
  flip << -1.0, 0.0, 0.0, 1.0;
  ASSERT_TRUE(P.PreimageUnderLinearMap(flip));
  ASSERT_TRUE(P.ComputeVertices());  // the preimage leaves them stale
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(-1.0, 0.0)), 2.0, 1e-15);
  EXPECT_NEAR(SupportOf(P, Eigen::Vector2d(1.0, 0.0)), 0.0, 1e-15);
  EXPECT_FALSE(P.PreimageUnderLinearMap(Eigen::Matrix2d::Zero()));
}

// The sorted-polygon operations against the facet-clipping reference (an independent implementation):
// random sequences of erosion, segment sums and linear maps give the same support function.
TEST(ConvexPolygon, AgreesWithFacetClipping) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ConvexPolygon fast(64, 1e-12);
    ASSERT_TRUE(fast.SetBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.5 + unit(rng))));
    HPolytope ref = HPolytope::FromBox(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, fast.vertex(0).y()));
    for (int step = 0; step < 10; ++step) {
      const Eigen::Vector2d r(0.05 * unit(rng), 0.05 * unit(rng));
      const bool fast_nonempty = fast.ErodeByBox(Eigen::Vector2d::Zero(), r);
      ref = ErodeByBox(ref, Eigen::Vector2d::Zero(), r);
      VertexEnumeration ve = EnumerateVertices(ref, 1e-12);
      ASSERT_EQ(fast_nonempty, !ve.empty) << "trial " << trial << " step " << step;
      if (!fast_nonempty) break;
      RemoveNonTouchingRows(&ref, &ve);
      const Eigen::Vector2d a(0.2 * normal(rng), 0.2 * normal(rng));
      ASSERT_TRUE(fast.AddSymmetricSegment(a));
      ref = MinkowskiSumSymmetricSegment(ref, ve, a);
      Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
      A(0, 1) = 0.3 * normal(rng);
      A(1, 0) = 0.1 * normal(rng);
      if (unit(rng) < 0.2) A.row(0) *= -1.0;
      ASSERT_TRUE(fast.PreimageUnderLinearMap(A));
      ASSERT_TRUE(fast.ComputeVertices());
      ref = PreimageUnderLinearMap(ref, A);
      ve = EnumerateVertices(ref, 1e-12);
      ASSERT_FALSE(ve.empty);
      RemoveNonTouchingRows(&ref, &ve);
      for (int probe = 0; probe < 20; ++probe) {
        const Eigen::Vector2d n = Eigen::Vector2d(normal(rng), normal(rng)).normalized();
        EXPECT_NEAR(SupportOf(fast, n), SupportOf(ve, n), 1e-9) << "trial " << trial << " step " << step;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(ConvexPolygon, CapacityExceededEmptiesThePolygon) {
  ConvexPolygon P(4, 0.0);
  ASSERT_TRUE(P.SetBox(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()));
  EXPECT_FALSE(P.AddSymmetricSegment(Eigen::Vector2d(1.0, 2.0)));  // needs 6 edges
  EXPECT_TRUE(P.empty());
}

TEST(ConvexPolygon, Throws) {
  EXPECT_THROW(ConvexPolygon(2, 0.0), std::invalid_argument);
  EXPECT_THROW(ConvexPolygon(8, -1.0), std::invalid_argument);
  EXPECT_THROW(ConvexPolygon(8, NAN), std::invalid_argument);
  const ConvexPolygon empty(8, 0.0);
  EXPECT_THROW(empty.ToHPolytope(), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::polytope
