#include "learning/online_standard_scaler.h"

#include <random>

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

TEST(OnlineStandardScalerTest, RunningStatisticsEqualBatchMeanAndPopulationVariance) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 500;
  Eigen::MatrixXd X(n, 3);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = 1000.0 + 0.01 * normal(rng);  // large offset, small spread
    X(i, 1) = -3.0 + 5.0 * normal(rng);
    X(i, 2) = normal(rng);
  }
  OnlineStandardScaler s(3);
  for (int i = 0; i < n; ++i) s.PartialFit(X.row(i).transpose());
  const Eigen::VectorXd mean = X.colwise().mean();
  const Eigen::VectorXd var = (X.rowwise() - mean.transpose()).array().square().colwise().mean();
  EXPECT_LT((s.mean() - mean).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(((s.var() - var).array() / var.array()).abs().maxCoeff(), 1e-8);
  EXPECT_EQ(s.n_samples_seen(), n);
  // Transformed data of the batch have mean 0 and variance 1.
  Eigen::MatrixXd Z(n, 3);
  for (int i = 0; i < n; ++i) Z.row(i) = s.Transform(X.row(i).transpose()).transpose();
  EXPECT_LT(Z.colwise().mean().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((Z.array().square().colwise().mean() - 1.0).abs().maxCoeff(), 1e-6);
}

TEST(OnlineStandardScalerTest, ConstantFeatureKeepsScaleOneAndIdentityBeforeFit) {
  OnlineStandardScaler s(2);
  EXPECT_EQ(s.Transform(Eigen::Vector2d(3.0, -4.0)), Eigen::Vector2d(3.0, -4.0));
  s.PartialFit(Eigen::Vector2d(0.1, 5.0));
  EXPECT_EQ(s.scale(), Eigen::Vector2d(1.0, 1.0));  // one sample: var = 0
  for (int i = 0; i < 20; ++i) s.PartialFit(Eigen::Vector2d(0.1, 5.0 + i));
  EXPECT_EQ(s.scale()(0), 1.0);
  EXPECT_GT(s.scale()(1), 1.0);
  s.Reset();
  EXPECT_EQ(s.n_samples_seen(), 0);
  EXPECT_TRUE(s.mean().isZero());
}

TEST(OnlineStandardScalerTest, ThrowsOnBadArguments) {
  EXPECT_THROW(OnlineStandardScaler(0), std::invalid_argument);
  OnlineStandardScaler s(2);
  EXPECT_THROW(s.PartialFit(Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  EXPECT_THROW(s.PartialFit(Eigen::Vector2d(NAN, 1)), std::invalid_argument);
  EXPECT_EQ(s.n_samples_seen(), 0);
  EXPECT_THROW(s.Transform(Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
