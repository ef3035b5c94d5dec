#include "zonotope/convex_prism.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace skyshield::zonotope {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

std::vector<Vector2d> UnitSquare() { return {{0, 0}, {1, 0}, {1, 1}, {0, 1}}; }

TEST(ConvexPrismTest, StoresCounterClockwiseAndContains) {
  std::vector<Vector2d> clockwise = UnitSquare();
  std::reverse(clockwise.begin(), clockwise.end());
  const ConvexPrism p(clockwise, 0.0, 2.0);
  const auto& v = p.vertices();
  ASSERT_EQ(v.size(), 4u);
  double area2 = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vector2d& a = v[i];
    const Vector2d& b = v[(i + 1) % v.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area2, 2.0, 1e-15);  // Positive: counter-clockwise.
  for (std::size_t k = 0; k < v.size(); ++k) {
    // Outward normals: the opposite vertex is on the inner side.
    EXPECT_LT(p.edge_normals()[k].dot(v[(k + 2) % v.size()]), p.edge_offsets()[k]);
    EXPECT_NEAR(p.edge_normals()[k].norm(), 1.0, 1e-15);
  }
  EXPECT_TRUE(p.Contains(Vector3d(0.5, 0.5, 1.0)));
  EXPECT_TRUE(p.Contains(Vector3d(1.0, 1.0, 2.0)));  // Closed set.
  EXPECT_FALSE(p.Contains(Vector3d(0.5, 0.5, 2.1)));
  EXPECT_FALSE(p.Contains(Vector3d(1.1, 0.5, 1.0)));
  EXPECT_FALSE(p.Contains(Vector3d(std::nan(""), 0.5, 1.0)));
  EXPECT_DOUBLE_EQ(p.SupportFunction(Vector3d(1.0, 1.0, -1.0)), 2.0);
}

TEST(ConvexPrismTest, ThrowsOnBadArguments) {
  EXPECT_THROW(ConvexPrism({{0, 0}, {1, 0}}, 0.0, 1.0), std::invalid_argument);  // fewer than 3 vertices
  EXPECT_THROW(ConvexPrism({{0, 0}, {1, 0}, {std::nan(""), 1}}, 0.0, 1.0), std::invalid_argument);  // non-finite
  EXPECT_THROW(ConvexPrism(UnitSquare(), 0.0, INFINITY), std::invalid_argument);  // non-finite height
  EXPECT_THROW(ConvexPrism({{0, 0}, {1, 0}, {2, 0}}, 0.0, 1.0), std::invalid_argument);  // zero area, collinear
  EXPECT_THROW(ConvexPrism({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, 0.0, 1.0), std::invalid_argument);  // repeated
  EXPECT_THROW(ConvexPrism({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}}, 0.0, 1.0), std::invalid_argument);  // collinear
  EXPECT_THROW(ConvexPrism({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}, 0.0, 1.0), std::invalid_argument);  // concave
  // A pentagram turns the same way at every vertex but winds twice.
  std::vector<Vector2d> star;
  for (int i = 0; i < 5; ++i) star.emplace_back(std::cos(4.0 * M_PI * i / 5.0), std::sin(4.0 * M_PI * i / 5.0));
  EXPECT_THROW(ConvexPrism(star, 0.0, 1.0), std::invalid_argument);  // self-intersecting
  EXPECT_THROW(ConvexPrism(UnitSquare(), 1.0, 1.0), std::invalid_argument);  // z_min >= z_max
  EXPECT_THROW(ConvexPrism(UnitSquare(), 2.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::zonotope
