#include "control/matrix_checks.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "util/shape_text.h"

namespace skyshield::control {
namespace {

using Eigen::MatrixXd;

TEST(MatrixChecksTest, RequireShape) {
  EXPECT_NO_THROW(RequireShape(MatrixXd::Zero(2, 3), 2, 3, "M"));
  EXPECT_THROW(RequireShape(MatrixXd::Zero(3, 2), 2, 3, "M"), std::invalid_argument);
  EXPECT_EQ(util::ShapeText(MatrixXd::Zero(3, 2)), "3 x 2");
}

TEST(MatrixChecksTest, RequireFinite) {
  MatrixXd M = MatrixXd::Ones(2, 2);
  EXPECT_NO_THROW(RequireFinite(M, "M"));
  M(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RequireFinite(M, "M"), std::invalid_argument);
  M(1, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(RequireFinite(M, "M"), std::invalid_argument);
}

TEST(MatrixChecksTest, RequireSymmetric) {
  MatrixXd M = (MatrixXd(2, 2) << 1.0, 2.0, 2.0, 1.0).finished();
  EXPECT_NO_THROW(RequireSymmetric(M, "M"));
  M(0, 1) += 1e-14;  // rounding-level asymmetry is accepted
  EXPECT_NO_THROW(RequireSymmetric(M, "M"));
  M(0, 1) += 1e-6;
  EXPECT_THROW(RequireSymmetric(M, "M"), std::invalid_argument);
  EXPECT_THROW(RequireSymmetric(MatrixXd::Zero(2, 3), "M"), std::invalid_argument);
}

TEST(MatrixChecksTest, RequireSymmetricPositiveSemidefinite) {
  EXPECT_NO_THROW(RequireSymmetricPositiveSemidefinite(MatrixXd::Zero(3, 3), "Q"));
  EXPECT_NO_THROW(RequireSymmetricPositiveSemidefinite(MatrixXd::Ones(3, 3), "Q"));  // rank 1
  EXPECT_THROW(RequireSymmetricPositiveSemidefinite(-MatrixXd::Identity(2, 2), "Q"),
               std::invalid_argument);
  EXPECT_THROW(RequireSymmetricPositiveSemidefinite((MatrixXd(2, 2) << 1, 1, 0, 1).finished(), "Q"),
               std::invalid_argument);  // not symmetric
}

TEST(MatrixChecksTest, RequireSymmetricPositiveDefinite) {
  EXPECT_NO_THROW(RequireSymmetricPositiveDefinite(MatrixXd::Identity(2, 2) * 1e-6, "R"));
  EXPECT_THROW(RequireSymmetricPositiveDefinite(MatrixXd::Ones(2, 2), "R"),
               std::invalid_argument);  // singular
  EXPECT_THROW(RequireSymmetricPositiveDefinite(MatrixXd(0, 0), "R"), std::invalid_argument);
  EXPECT_THROW(RequireSymmetricPositiveDefinite((MatrixXd(2, 2) << 1, 0.5, 0, 1).finished(), "R"),
               std::invalid_argument);  // not symmetric
}

TEST(MatrixChecksTest, SpectralRadius) {
  EXPECT_DOUBLE_EQ(SpectralRadius((MatrixXd(2, 2) << 0.0, -2.0, 2.0, 0.0).finished()), 2.0);
  EXPECT_DOUBLE_EQ(SpectralRadius((MatrixXd(2, 2) << 0.5, 7.0, 0.0, -0.9).finished()), 0.9);
  EXPECT_EQ(SpectralRadius(MatrixXd(0, 0)), 0.0);
}

}  // namespace
}  // namespace skyshield::control
