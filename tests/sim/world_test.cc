#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skyshield::sim {
namespace {

using V2 = Eigen::Vector2d;

WallPiece Piece(const std::string& name, const std::string& group, double x0, double x1) {
  return {name, group,
          zonotope::ConvexPrism({V2(x0, 0), V2(x1, 0), V2(x1, 1), V2(x0, 1)}, 0.0, 1.0)};
}

TEST(WorldTest, GroupsPiecesOfOnePhysicalWall) {
  const World w(0.0, {Piece("a1", "a", 1, 2), Piece("b", "", 3, 4), Piece("a2", "a", 2, 2.5),
                      Piece("c", "", 5, 6)});
  ASSERT_EQ(w.wall_groups().size(), 3u);
  EXPECT_EQ(w.wall_groups()[0], (std::vector<int>{0, 2}));
  EXPECT_EQ(w.wall_groups()[1], (std::vector<int>{1}));
  EXPECT_EQ(w.wall_groups()[2], (std::vector<int>{3}));
  EXPECT_EQ(w.Obstacles().size(), 4u);
}

TEST(WorldTest, ClearanceIsTheSmallerOfWallsAndFloor) {
  const World w(0.1, {Piece("near", "", 1.0, 2.0), Piece("far", "", 3.0, 4.0)});
  const Eigen::Vector3d half(0.05, 0.05, 0.03);
  FootprintClearance c = w.Clearance(Eigen::Vector3d(0.5, 0.5, 0.5), half);
  EXPECT_NEAR(c.wall_clearance_m, 0.45, 1e-15);
  EXPECT_EQ(c.nearest_wall, 0);
  EXPECT_NEAR(c.floor_clearance_m, 0.5 - 0.03 - 0.1, 1e-15);
  EXPECT_NEAR(c.clearance_m, 0.37, 1e-15);
  c = w.Clearance(Eigen::Vector3d(0.98, 0.5, 0.5), half);  // overlapping the near wall by 3 cm
  EXPECT_NEAR(c.wall_clearance_m, -0.03, 1e-15);
  EXPECT_LT(c.clearance_m, 0.0);
}

TEST(WorldTest, NoWallsMeansInfiniteWallClearance) {
  const World w(0.0, {});
  const FootprintClearance c =
      w.Clearance(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.05, 0.05, 0.03));
  EXPECT_TRUE(std::isinf(c.wall_clearance_m));
  EXPECT_EQ(c.nearest_wall, -1);
  EXPECT_NEAR(c.clearance_m, 0.97, 1e-15);
  EXPECT_THROW(w.Clearance(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-1, 0, 0)),
               std::invalid_argument);
}

TEST(WorldTest, ThrowsOnBadInput) {
  EXPECT_THROW(World(std::numeric_limits<double>::infinity(), {}), std::invalid_argument);
  EXPECT_THROW(World(0.0, {Piece("x", "", 1, 2), Piece("x", "", 3, 4)}), std::invalid_argument);
  CanyonRegions bad;
  bad.narrow_y_min_m = 1.7;  // after narrow_y_max_m
  EXPECT_THROW(World(0.0, {}, bad), std::invalid_argument);
}

TEST(CanyonRegionsTest, ThePapersRegions) {
  const CanyonRegions r;
  EXPECT_TRUE(r.InEvaluationRegion(0.0, 1.2));
  EXPECT_TRUE(r.InEvaluationRegion(-0.4, 1.7));
  EXPECT_FALSE(r.InEvaluationRegion(0.41, 1.5));
  EXPECT_FALSE(r.InEvaluationRegion(0.0, 1.19));
  EXPECT_TRUE(r.InNarrowPart(1.4));
  EXPECT_TRUE(r.InNarrowPart(1.6));
  EXPECT_FALSE(r.InNarrowPart(1.61));
  EXPECT_TRUE(r.InOpenSpace(0.99));
  EXPECT_FALSE(r.InOpenSpace(1.0));
  CanyonRegions empty;
  empty.evaluation_x_max_m = empty.evaluation_x_min_m;
  EXPECT_THROW(empty.Validate(), std::invalid_argument);
  CanyonRegions nan;
  nan.exit_y_m = std::nan("");
  EXPECT_THROW(nan.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::sim
