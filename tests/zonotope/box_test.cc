#include "zonotope/box.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace skyshield::zonotope {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

TEST(BoxTest, CornersCenterRadius) {
  const Box b(Vector2d(-1.0, 2.0), Vector2d(3.0, 2.0));
  EXPECT_EQ(b.dimension(), 2);
  EXPECT_EQ(b.center(), Vector2d(1.0, 2.0));
  EXPECT_EQ(b.radius(), Vector2d(2.0, 0.0));
  const Box c = Box::FromCenterRadius(Vector2d(1.0, 2.0), Vector2d(2.0, 0.0));
  EXPECT_EQ(c.lower(), b.lower());
  EXPECT_EQ(c.upper(), b.upper());
}

TEST(BoxTest, ContainsPointWithTolerance) {
  const Box b(Vector2d(0.0, 0.0), Vector2d(1.0, 1.0));
  EXPECT_TRUE(b.Contains(Vector2d(0.0, 1.0)));
  EXPECT_FALSE(b.Contains(Vector2d(1.0 + 1e-12, 0.5)));
  EXPECT_TRUE(b.Contains(Vector2d(1.0 + 1e-12, 0.5), 1e-9));
  EXPECT_FALSE(b.Contains(Vector2d(std::nan(""), 0.5), 1.0));
}

TEST(BoxTest, ContainsBox) {
  const Box b(Vector2d(0.0, 0.0), Vector2d(1.0, 1.0));
  EXPECT_TRUE(b.ContainsBox(Box(Vector2d(0.0, 0.2), Vector2d(1.0, 0.3))));
  EXPECT_FALSE(b.ContainsBox(Box(Vector2d(-0.1, 0.2), Vector2d(1.0, 0.3))));
}

TEST(BoxTest, ThrowsOnBadArguments) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Box(VectorXd::Zero(2), VectorXd::Zero(3)), std::invalid_argument);             // size mismatch
  EXPECT_THROW(Box(VectorXd(0), VectorXd(0)), std::invalid_argument);                          // empty
  EXPECT_THROW(Box(Vector2d(0.0, -inf), Vector2d(1.0, 1.0)), std::invalid_argument);           // non-finite
  EXPECT_THROW(Box(Vector2d(0.0, 2.0), Vector2d(1.0, 1.0)), std::invalid_argument);            // lower > upper
  EXPECT_THROW(Box::FromCenterRadius(VectorXd::Zero(2), VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(Box::FromCenterRadius(VectorXd(0), VectorXd(0)), std::invalid_argument);
  EXPECT_THROW(Box::FromCenterRadius(Vector2d(0.0, std::nan("")), Vector2d(1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(Box::FromCenterRadius(Vector2d(0.0, 0.0), Vector2d(1.0, -1.0)), std::invalid_argument);
  const Box b(Vector2d(0.0, 0.0), Vector2d(1.0, 1.0));
  EXPECT_THROW(b.Contains(VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(b.ContainsBox(Box(VectorXd::Zero(3), VectorXd::Ones(3))), std::invalid_argument);
}

TEST(BoxTest, AssignReusesStorageAndValidates) {
  Box box(VectorXd::Zero(3), VectorXd::Ones(3));
  const double* storage = box.lower().data();
  box.Assign(VectorXd::Constant(3, -2.0), VectorXd::Constant(3, 2.0));
  EXPECT_EQ(box.lower().data(), storage);
  EXPECT_EQ(box.lower(), VectorXd::Constant(3, -2.0));
  EXPECT_EQ(box.upper(), VectorXd::Constant(3, 2.0));
  // Bad corners throw and leave the box as it was.
  EXPECT_THROW(box.Assign(VectorXd::Ones(3), VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(box.Assign(VectorXd::Constant(3, std::nan("")), VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(box.Assign(VectorXd::Zero(2), VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_EQ(box.lower(), VectorXd::Constant(3, -2.0));
  EXPECT_EQ(box.upper(), VectorXd::Constant(3, 2.0));
  // A new dimension is allowed (with new storage).
  box.Assign(VectorXd::Zero(2), VectorXd::Ones(2));
  EXPECT_EQ(box.dimension(), 2);
}

}  // namespace
}  // namespace skyshield::zonotope
