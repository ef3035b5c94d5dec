#include "sim/prism_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "zonotope/box.h"
#include "zonotope/disjointness.h"

namespace skyshield::sim {
namespace {

using V2 = Eigen::Vector2d;

zonotope::ConvexPrism UnitCube() {
  return zonotope::ConvexPrism({V2(0, 0), V2(1, 0), V2(1, 1), V2(0, 1)}, 0.0, 1.0);
}

TEST(DistancePointToPrismTest, AnalyticCases) {
  const auto cube = UnitCube();
  PointPrismDistance d = DistancePointToPrism(Eigen::Vector3d(2.0, 0.5, 0.5), cube);
  EXPECT_NEAR(d.distance_m, 1.0, 1e-15);
  EXPECT_TRUE(d.nearest_point.isApprox(Eigen::Vector3d(1.0, 0.5, 0.5)));
  EXPECT_TRUE(d.outward_direction.isApprox(Eigen::Vector3d::UnitX()));

  d = DistancePointToPrism(Eigen::Vector3d(2.0, 2.0, 0.5), cube);  // beyond a vertical edge
  EXPECT_NEAR(d.distance_m, std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(d.outward_direction.isApprox(Eigen::Vector3d(1, 1, 0).normalized()));

  d = DistancePointToPrism(Eigen::Vector3d(0.5, 0.5, 3.0), cube);  // above the top
  EXPECT_NEAR(d.distance_m, 2.0, 1e-15);
  EXPECT_TRUE(d.outward_direction.isApprox(Eigen::Vector3d::UnitZ()));

  d = DistancePointToPrism(Eigen::Vector3d(2.0, 0.5, 2.0), cube);  // beyond a top edge
  EXPECT_NEAR(d.distance_m, std::sqrt(2.0), 1e-15);

  d = DistancePointToPrism(Eigen::Vector3d(0.5, 0.2, 0.5), cube);  // inside, nearest face y = 0
  EXPECT_EQ(d.distance_m, 0.0);
  EXPECT_TRUE(d.outward_direction.isApprox(-Eigen::Vector3d::UnitY()));
}

TEST(DistancePointToPrismTest, SlantedEdge) {
  // The canyon's converging wall face from (0.45, 1.0) to (0.12, 1.4).
  const zonotope::ConvexPrism wall({V2(0.45, 1.0), V2(0.50, 1.0), V2(0.17, 1.4), V2(0.12, 1.4)},
                                   0.0, 1.0);
  const Eigen::Vector3d q(0.0, 1.2, 0.5);
  const PointPrismDistance d = DistancePointToPrism(q, wall);
  const V2 a(0.45, 1.0), b(0.12, 1.4);
  const V2 e = (b - a).normalized();
  const double perpendicular =
      std::abs((V2(q.x(), q.y()) - a).x() * e.y() - (V2(q.x(), q.y()) - a).y() * e.x());
  EXPECT_NEAR(d.distance_m, perpendicular, 1e-12);
  EXPECT_LT(d.outward_direction.x(), 0.0);  // from the wall towards the canyon's centre
  EXPECT_LT(d.outward_direction.y(), 0.0);  // and back towards the entrance
}

TEST(DistancePointToPrismTest, ThrowsOnNonFinitePoint) {
  EXPECT_THROW(DistancePointToPrism(Eigen::Vector3d(std::nan(""), 0, 0), UnitCube()),
               std::invalid_argument);
}

TEST(SignedDistanceBoxToPrismTest, AnalyticCases) {
  const auto cube = UnitCube();
  const Eigen::Vector3d half(0.5, 0.5, 0.5);
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(3.0, 0.5, 0.5), half, cube), 1.5, 1e-15);
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(3.0, 3.0, 0.5), half, cube), std::sqrt(4.5),
              1e-12);
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(3.0, 0.5, 3.0), half, cube), std::sqrt(4.5),
              1e-12);
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(1.5, 0.5, 0.5), half, cube), 0.0,
              1e-15);  // touching
  // Overlap: minus the smallest separating-axis penetration.
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(1.3, 0.5, 0.5), half, cube), -0.2, 1e-15);
  EXPECT_NEAR(SignedDistanceBoxToPrism(Eigen::Vector3d(0.5, 0.5, 1.45), half, cube), -0.05, 1e-15);
}

// A random strictly convex polygon: sorted angles on an ellipse.
std::vector<V2> RandomConvexPolygon(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 3 + static_cast<int>(u(rng) * 6);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(2.0 * M_PI * u(rng));
  std::sort(angles.begin(), angles.end());
  const V2 c(4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0);
  const double rx = 0.2 + u(rng), ry = 0.2 + u(rng);
  std::vector<V2> v;
  for (double a : angles) v.push_back(c + V2(rx * std::cos(a), ry * std::sin(a)));
  return v;
}

double SegmentDistance(const V2& p, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

TEST(SignedDistanceBoxToPrismTest, AgreesWithSeparatingAxisDisjointnessAndBruteForceDistance) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int disjoint_cases = 0, overlapping_cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<V2> polygon = RandomConvexPolygon(rng);
    zonotope::ConvexPrism prism(polygon, 0.0, 1.0);
    const Eigen::Vector3d center(4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0, 1.5 * u(rng) - 0.2);
    const Eigen::Vector3d half(0.05 + 0.4 * u(rng), 0.05 + 0.4 * u(rng), 0.05 + 0.2 * u(rng));
    const double d = SignedDistanceBoxToPrism(center, half, prism);
    // Independent decision of overlap: the zonotope library's exact box–prism test.
    const zonotope::Box box = zonotope::Box::FromCenterRadius(center, half);
    const bool disjoint = zonotope::AreDisjoint(box, prism, 0.0).disjoint;
    if (std::abs(d) > 1e-9) {
      EXPECT_EQ(disjoint, d > 0.0) << trial;
    }
    if (!(d > 1e-9)) {
      ++overlapping_cases;
      continue;
    }
    ++disjoint_cases;
    // Brute force: the planar distance by vertex-to-segment of both outlines, sampled edges of the
    // rectangle (a different enumeration), combined with the z gap.
    const std::vector<V2> rect = {V2(center.x() - half.x(), center.y() - half.y()),
                                  V2(center.x() + half.x(), center.y() - half.y()),
                                  V2(center.x() + half.x(), center.y() + half.y()),
                                  V2(center.x() - half.x(), center.y() + half.y())};
    double d_xy = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) {
      for (int s = 0; s <= 400; ++s) {
        const V2 p = rect[i] + (rect[(i + 1) % 4] - rect[i]) * (s / 400.0);
        for (size_t k = 0; k < polygon.size(); ++k) {
          d_xy = std::min(d_xy, SegmentDistance(p, polygon[k], polygon[(k + 1) % polygon.size()]));
        }
      }
    }
    // Planar overlap (then d_xy = 0) by the zonotope library's test on a flat copy of the box.
    const zonotope::Box flat = zonotope::Box::FromCenterRadius(
        Eigen::Vector3d(center.x(), center.y(), 0.5), Eigen::Vector3d(half.x(), half.y(), 0.1));
    if (!zonotope::AreDisjoint(flat, prism, 0.0).disjoint) d_xy = 0.0;
    const double d_z = std::max({0.0, prism.z_min_m() - (center.z() + half.z()),
                                 (center.z() - half.z()) - prism.z_max_m()});
    const double brute = std::hypot(d_xy, d_z);
    // Sampling the rectangle's edges at 1/400 of their length overestimates by at most that
    // spacing.
    EXPECT_LE(d, brute + 1e-12) << trial;
    EXPECT_GE(d, brute - 2.0 * half.maxCoeff() / 400.0 - 1e-12) << trial;
  }
  EXPECT_GT(disjoint_cases, 100);
  EXPECT_GT(overlapping_cases, 20);
}

TEST(SignedDistanceBoxToPrismTest, ThrowsOnBadBox) {
  const auto cube = UnitCube();
  EXPECT_THROW(
      SignedDistanceBoxToPrism(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Ones(), cube),
      std::invalid_argument);
  EXPECT_THROW(SignedDistanceBoxToPrism(Eigen::Vector3d::Zero(), Eigen::Vector3d(-0.1, 1, 1), cube),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::sim
