#include "zonotope/containment.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util.h"
#include "zonotope/containment_internal.h"
#include "zonotope/halfspace_representation.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using testing::CubeVertexImages;
using testing::RandomZonotope;

// Every witness must prove what it claims: the direction has h_inner(d) > h_outer(d), the point is in inner and
// beyond outer's support plane along d.
void ExpectValidWitness(const ContainmentResult& r, const Zonotope& inner, const Zonotope& outer) {
  ASSERT_FALSE(r.contained);
  if (r.witness_direction) {
    const VectorXd& d = *r.witness_direction;
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_GT(inner.SupportFunction(d), outer.SupportFunction(d));
    ASSERT_TRUE(r.witness_point.has_value());
    const VectorXd& p = *r.witness_point;
    EXPECT_GT(d.dot(p), outer.SupportFunction(d) - 1e-15 * (1 + std::abs(d.dot(p))));
    EXPECT_TRUE(internal::PointInZonotopeLp(inner.center(), inner.generators(), p, 1e-9));
  } else {
    EXPECT_FALSE(r.witness_point.has_value());
  }
}

ContainmentResult IsSubset2DOf(const Zonotope& inner, const Zonotope& outer, double tol = 1e-9) {
  return IsSubset2D(inner.center(), inner.generators(), outer.center(), outer.generators(), tol);
}

TEST(Containment2DTest, AnalyticSquares) {
  const Zonotope outer = Zonotope::FromBox(Box(Vector2d(-1, -1), Vector2d(1, 1)));
  MatrixXd diamond(2, 2);
  diamond << 0.5, 0.5, 0.5, -0.5;  // |x| + |y| ≤ 1: touches the square's edges at its vertices.
  EXPECT_TRUE(IsSubset(Zonotope(Vector2d(0, 0), 0.99 * diamond), outer).contained);
  EXPECT_FALSE(IsSubset(Zonotope(Vector2d(0, 0), 1.0 * diamond), outer).contained);  // Touching: fails closed.
  EXPECT_TRUE(IsSubset(Zonotope(Vector2d(0, 0), 1.0 * diamond), outer).exact);
  EXPECT_FALSE(IsSubset(Zonotope(Vector2d(0, 0), 1.0 * diamond), outer).witness_direction.has_value());
  const ContainmentResult shifted = IsSubset(Zonotope(Vector2d(0.2, 0), 1.0 * diamond), outer);
  EXPECT_FALSE(shifted.contained);
  EXPECT_TRUE(shifted.exact);
  ASSERT_TRUE(shifted.witness_direction.has_value());
  EXPECT_TRUE(shifted.witness_direction->isApprox(Vector2d(1, 0), 1e-12));
  ExpectValidWitness(shifted, Zonotope(Vector2d(0.2, 0), 1.0 * diamond), outer);
  // The margin: 1e-6 inside passes with tol 1e-9, not with tol 1e-5.
  const Zonotope near = Zonotope::FromBox(Box(Vector2d(-1 + 1e-6, -0.5), Vector2d(1 - 1e-6, 0.5)));
  EXPECT_TRUE(IsSubset(near, outer, ContainmentAlgorithm::kAuto, 1e-9).contained);
  EXPECT_FALSE(IsSubset(near, outer, ContainmentAlgorithm::kAuto, 1e-5).contained);
  EXPECT_TRUE(IsSubset(near, outer, ContainmentAlgorithm::kAuto, 1e-5).exact);
}

TEST(Containment2DTest, FlatOuterSegmentAndPoint) {
  MatrixXd G(2, 3);
  G << 1, 2, -0.5, 1, 2, -0.5;  // All along (1, 1): the segment from −(3.5, 3.5) to (3.5, 3.5), centre (1, 0).
  const Zonotope segment(Vector2d(1, 0), G);
  MatrixXd g(2, 1);
  g << 1, 1;
  EXPECT_TRUE(IsSubset(Zonotope(Vector2d(1, 0), g), segment).contained);
  EXPECT_TRUE(IsSubset(Zonotope::FromPoint(Vector2d(2, 1)), segment).contained);
  EXPECT_TRUE(IsSubset2DOf(Zonotope(Vector2d(1, 0), g), segment).contained);
  // Off the line by 1e-6: not contained, with a witness normal to the line.
  const Zonotope off(Vector2d(1, 1e-6), g);
  const ContainmentResult r = IsSubset(off, segment);
  EXPECT_FALSE(r.contained);
  ASSERT_TRUE(r.witness_direction.has_value());
  EXPECT_NEAR(std::abs(r.witness_direction->dot(Vector2d(1, 1).normalized())), 0.0, 1e-12);
  ExpectValidWitness(r, off, segment);
  // Past the end.
  const Zonotope long_segment(Vector2d(1, 0), 4.0 * g);
  const ContainmentResult past = IsSubset(long_segment, segment);
  EXPECT_FALSE(past.contained);
  ExpectValidWitness(past, long_segment, segment);
  // A full-dimensional inner is never inside a segment.
  EXPECT_FALSE(IsSubset(Zonotope(Vector2d(1, 0), 0.01 * MatrixXd::Identity(2, 2)), segment).contained);

  const Zonotope point = Zonotope::FromPoint(Vector2d(3, 4));
  EXPECT_TRUE(IsSubset(Zonotope::FromPoint(Vector2d(3, 4 + 1e-12)), point).contained);
  const ContainmentResult miss = IsSubset(Zonotope::FromPoint(Vector2d(3, 4.1)), point);
  EXPECT_FALSE(miss.contained);
  ExpectValidWitness(miss, Zonotope::FromPoint(Vector2d(3, 4.1)), point);
  EXPECT_FALSE(IsSubset(Zonotope(Vector2d(3, 4), g), point).contained);
  // Zero columns make no facet.
  MatrixXd with_zero(2, 3);
  with_zero << 1, 0, 0, 0, 0, 1;
  EXPECT_TRUE(IsSubset(Zonotope::FromPoint(Vector2d(0.5, 0.5)), Zonotope(Vector2d(0, 0), with_zero)).contained);
}

// The exact 2-D test against brute force: all vertices of inner against the convex hull of outer's vertex images
// (Andrew's monotone chain), every algorithm and entry point.
TEST(Containment2DTest, AgreesWithBruteForceOnRandomCases) {
  std::mt19937 rng(2024);
  int contained = 0;
  int not_contained = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int g_in = trial % 6;
    const int g_out = 1 + (trial / 6) % 6;
    const Zonotope inner = RandomZonotope(rng, 2, g_in, 0.6, 0.35);
    const Zonotope outer = RandomZonotope(rng, 2, g_out, 0.2, 1.0);
    std::vector<Vector2d> outer_points;
    for (const VectorXd& v : CubeVertexImages(outer)) outer_points.emplace_back(v);
    const std::vector<Vector2d> hull = testing::ConvexHull2D(outer_points);
    if (hull.size() < 3) continue;
    double margin = std::numeric_limits<double>::infinity();
    for (const VectorXd& v : CubeVertexImages(inner)) margin = std::min(margin, testing::PolygonMargin(hull, v));
    if (std::abs(margin) < 1e-7) continue;  // Too close to call.
    const bool expected = margin > 0.0;
    (expected ? contained : not_contained) += 1;
    for (ContainmentAlgorithm algorithm :
         {ContainmentAlgorithm::kAuto, ContainmentAlgorithm::kFacetNormals2D, ContainmentAlgorithm::kHalfspace}) {
      const ContainmentResult r = IsSubset(inner, outer, algorithm);
      ASSERT_EQ(r.contained, expected) << "trial " << trial << " algorithm " << static_cast<int>(algorithm);
      EXPECT_TRUE(r.exact);
      if (!expected) {
        EXPECT_TRUE(r.witness_direction.has_value());
        ExpectValidWitness(r, inner, outer);
      }
    }
    const ContainmentResult raw = IsSubset2DOf(inner, outer);
    ASSERT_EQ(raw.contained, expected) << "trial " << trial;
    if (!expected) ExpectValidWitness(raw, inner, outer);
  }
  EXPECT_GT(contained, 300);
  EXPECT_GT(not_contained, 300);
}

// Outer sets with more than 32 facets take the kernel's plain-loop path; it must agree with the general
// H-representation code.
TEST(Containment2DTest, ManyFacetsAgreeWithHalfspace) {
  std::mt19937 rng(606);
  int contained = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Zonotope outer = RandomZonotope(rng, 2, 33 + trial % 10, 0.2, 0.3);
    const Zonotope inner = RandomZonotope(rng, 2, 1 + trial % 8, 4.0, 1.5);
    const ContainmentResult a = IsSubset(inner, outer);
    ASSERT_EQ(a.contained, IsSubset(inner, outer, ContainmentAlgorithm::kHalfspace).contained) << trial;
    contained += a.contained ? 1 : 0;
    if (!a.contained) ExpectValidWitness(a, inner, outer);
  }
  EXPECT_GT(contained, 30);
  EXPECT_LT(contained, 170);
}

TEST(Containment2DTest, IsSubset2DAcceptsBlocksOfLargerMatrices) {
  // A 2-row block of a 6-row matrix, as the shield passes it.
  std::mt19937 rng(9);
  const MatrixXd G6 = testing::RandomMatrix(rng, 6, 10);
  const VectorXd c6 = testing::RandomVector(rng, 6);
  const Eigen::Matrix2Xd Gi = 0.1 * G6.middleRows(2, 2);
  const ContainmentResult a = IsSubset2D(0.1 * c6.segment<2>(2), Gi, c6.segment<2>(2), G6.middleRows(2, 2));
  const Zonotope inner(0.1 * c6.segment<2>(2), Gi);
  const Zonotope outer(c6.segment<2>(2), G6.middleRows(2, 2));
  EXPECT_EQ(a.contained, IsSubset(inner, outer).contained);
  // Non-finite data fails closed.
  Eigen::Matrix2Xd bad = Gi;
  bad(0, 0) = std::nan("");
  const ContainmentResult b = IsSubset2D(c6.segment<2>(2), bad, c6.segment<2>(2), G6.middleRows(2, 2));
  EXPECT_FALSE(b.contained);
  EXPECT_FALSE(b.exact);
}

// 3-D halfspace test against brute force: inner scaled by 1 ± 1e-6 about its centre, all vertices tested for
// membership in outer by the point-in-zonotope LP (another method than the H-representation).
TEST(ContainmentHalfspaceTest, AgreesWithVertexLpOnRandom3DCases) {
  std::mt19937 rng(77);
  int decided = 0;
  int contained = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int g_in = 1 + trial % 5;
    const int g_out = 2 + (trial / 5) % 6;
    const Zonotope inner = RandomZonotope(rng, 3, g_in, 0.4, 0.3);
    const Zonotope outer = RandomZonotope(rng, 3, g_out, 0.2, 1.0);
    auto all_vertices_in = [&](double scale) {
      const Zonotope scaled(inner.center(), scale * inner.generators());
      for (const VectorXd& v : CubeVertexImages(scaled)) {
        if (!internal::PointInZonotopeLp(outer.center(), outer.generators(), v, 1e-12)) return false;
      }
      return true;
    };
    const ContainmentResult r = IsSubset(inner, outer, ContainmentAlgorithm::kHalfspace);
    const ContainmentResult a = IsSubset(inner, outer);
    EXPECT_EQ(r.contained, a.contained);
    EXPECT_TRUE(r.exact);
    if (all_vertices_in(1.0 + 1e-6)) {
      EXPECT_TRUE(r.contained) << "trial " << trial;
      ++decided;
      ++contained;
    } else if (!all_vertices_in(1.0 - 1e-6)) {
      EXPECT_FALSE(r.contained) << "trial " << trial;
      EXPECT_TRUE(r.witness_direction.has_value());
      ExpectValidWitness(r, inner, outer);
      ++decided;
    }
  }
  EXPECT_GT(decided, 350);
  EXPECT_GT(contained, 40);
  EXPECT_LT(contained, decided - 40);
}

TEST(ContainmentHalfspaceTest, DegenerateOuterIn3D) {
  // A square in the plane z = 1 and a segment along x.
  const Zonotope square = Zonotope::FromBox(Box(Eigen::Vector3d(-1, -1, 1), Eigen::Vector3d(1, 1, 1)));
  const Zonotope small = Zonotope::FromBox(Box(Eigen::Vector3d(-0.5, -0.2, 1), Eigen::Vector3d(0.5, 0.2, 1)));
  EXPECT_TRUE(IsSubset(small, square, ContainmentAlgorithm::kHalfspace).contained);
  EXPECT_TRUE(IsSubset(small, square).contained);
  const Zonotope lifted = small.Translate(Eigen::Vector3d(0, 0, 1e-6));
  const ContainmentResult r = IsSubset(lifted, square, ContainmentAlgorithm::kHalfspace);
  EXPECT_FALSE(r.contained);
  ExpectValidWitness(r, lifted, square);
  // A rotated plane (no coordinate structure): generators (1, 1, 0) and (0, 1, 1).
  MatrixXd P(3, 2);
  P << 1, 0, 1, 1, 0, 1;
  const Zonotope plane(Eigen::Vector3d(0, 0, 0), P);
  EXPECT_TRUE(IsSubset(Zonotope(Eigen::Vector3d(0, 0, 0), 0.5 * P), plane, ContainmentAlgorithm::kHalfspace).contained);
  EXPECT_FALSE(IsSubset(Zonotope(Eigen::Vector3d(0, 0, 0), 1.5 * P), plane, ContainmentAlgorithm::kHalfspace).contained);
  const HalfspaceRepresentation h = ComputeHalfspaceRepresentation(plane);
  EXPECT_EQ(h.rank, 2);
  ASSERT_EQ(h.flat_normals.cols(), 1);
  EXPECT_NEAR(std::abs(h.flat_normals.col(0).dot(Eigen::Vector3d(1, -1, 1).normalized())), 1.0, 1e-12);
  const Zonotope segment(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, 0, 0));
  EXPECT_TRUE(IsSubset(Zonotope::FromPoint(Eigen::Vector3d(2.5, 2, 3)), segment, ContainmentAlgorithm::kHalfspace).contained);
  EXPECT_FALSE(IsSubset(Zonotope::FromPoint(Eigen::Vector3d(3.5, 2, 3)), segment, ContainmentAlgorithm::kHalfspace).contained);
  EXPECT_EQ(ComputeHalfspaceRepresentation(Zonotope::FromPoint(Eigen::Vector3d(1, 2, 3))).rank, 0);
}

TEST(ContainsPointTest, AgreesAcrossDimensions) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 5;
    const Zonotope z = RandomZonotope(rng, n, 1 + trial % 7);
    // Points of z, and points pushed out along a direction beyond its support.
    const VectorXd inside = testing::RandomPoint(rng, z);
    EXPECT_TRUE(ContainsPoint(z, inside)) << "trial " << trial;
    const VectorXd d = testing::RandomVector(rng, n).normalized();
    const VectorXd outside = z.SupportPoint(d) + 1e-3 * d;
    EXPECT_FALSE(ContainsPoint(z, outside)) << "trial " << trial;
    EXPECT_TRUE(ContainsPoint(z, z.SupportPoint(d)));  // On the boundary: lenient.
    EXPECT_TRUE(ContainsPoint(z, z.SupportPoint(d) + 1e-10 * d, 1e-9));
  }
}

TEST(ContainmentTest, ThrowsOnBadArguments) {
  const Zonotope z2 = Zonotope::FromPoint(Vector2d(0, 0));
  const Zonotope z3 = Zonotope::FromPoint(Eigen::Vector3d(0, 0, 0));
  EXPECT_THROW(IsSubset(z2, z3), std::invalid_argument);                                        // dimensions
  EXPECT_THROW(IsSubset(z2, z2, ContainmentAlgorithm::kAuto, -1.0), std::invalid_argument);    // tol < 0
  EXPECT_THROW(IsSubset(z2, z2, ContainmentAlgorithm::kAuto, std::nan("")), std::invalid_argument);
  EXPECT_THROW(IsSubset(z3, z3, ContainmentAlgorithm::kFacetNormals2D), std::invalid_argument);  // not 2-D
  std::mt19937 rng(1);
  const Zonotope big = RandomZonotope(rng, 6, 40);  // C(40, 5) = 658008 subsets > 1e5.
  EXPECT_THROW(ComputeHalfspaceRepresentation(big, 1e5), std::invalid_argument);
  EXPECT_THROW(IsSubset(big, RandomZonotope(rng, 6, 60), ContainmentAlgorithm::kHalfspace),  // C(60, 5) > 1e6
               std::invalid_argument);
  EXPECT_THROW(IsSubset2D(Vector2d(0, 0), Eigen::Matrix2Xd(2, 0), Vector2d(0, 0), Eigen::Matrix2Xd(2, 0), -1.0),
               std::invalid_argument);
  EXPECT_THROW(DecoupledBlocks(z2, z3), std::invalid_argument);
  EXPECT_THROW(DecoupledBlocks(z2, z2, -1.0), std::invalid_argument);
  EXPECT_THROW(ContainsPoint(z2, Eigen::Vector3d(0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(ContainsPoint(z2, Vector2d(std::nan(""), 0)), std::invalid_argument);
  EXPECT_THROW(ContainsPoint(z2, Vector2d(0, 0), -1.0), std::invalid_argument);
}

TEST(ContainmentTest, IsSubset2DContainedIsTheDecisionOfIsSubset2D) {
  std::mt19937 rng(2024);
  int contained = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Zonotope outer = RandomZonotope(rng, 2, 1 + trial % 9, 0.2, 1.0);
    Zonotope inner = RandomZonotope(rng, 2, trial % 12, 0.5, 0.15 + 0.1 * (trial % 4));
    const ContainmentResult full = IsSubset2D(inner.center(), inner.generators(), outer.center(), outer.generators());
    const bool decision = IsSubset2DContained(inner.center(), inner.generators(), outer.center(), outer.generators());
    ASSERT_EQ(decision, full.contained) << "trial " << trial;
    contained += decision;
  }
  EXPECT_GT(contained, 200);
  EXPECT_LT(contained, 2800);
  EXPECT_THROW(IsSubset2DContained(Vector2d::Zero(), MatrixXd::Identity(2, 2), Vector2d::Zero(),
                                   MatrixXd::Identity(2, 2), -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
