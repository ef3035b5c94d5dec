#include "learning/sgd_regressor.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

TEST(SgdRegressorTest, RecoversKnownCoefficientsOnSyntheticLinearData) {
  // y = w*ᵀx + b* + noise, x ~ N(0, I): SGD with a small penalty converges to ≈ (w*, b*).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::VectorXd w_true = (Eigen::VectorXd(5) << 1.5, -2.0, 0.5, 0.0, 3.0).finished();
  const double b_true = -0.7;
  SgdRegressorConfig cfg;
  cfg.alpha = 1e-6;
  cfg.eta0 = 0.02;
  cfg.power_t = 0.25;
  SgdRegressor reg(5, cfg);
  Eigen::VectorXd x(5);
  for (int i = 0; i < 20000; ++i) {
    for (int j = 0; j < 5; ++j) x(j) = normal(rng);
    reg.PartialFit(x, w_true.dot(x) + b_true + 0.01 * normal(rng));
  }
  EXPECT_LT((reg.coef() - w_true).cwiseAbs().maxCoeff(), 0.01) << reg.coef().transpose();
  EXPECT_NEAR(reg.intercept(), b_true, 0.01);
  EXPECT_EQ(reg.samples_seen(), 20000);
  EXPECT_DOUBLE_EQ(reg.t(), 20001.0);
}

TEST(SgdRegressorTest, LearningRateScheduleEqualsInvscalingFormula) {
  SgdRegressorConfig cfg;
  cfg.eta0 = 0.3;
  cfg.power_t = 0.4;
  SgdRegressor reg(2, cfg);
  for (int t = 1; t <= 50; ++t) {
    EXPECT_DOUBLE_EQ(reg.NextLearningRate(), 0.3 / std::pow(static_cast<double>(t), 0.4)) << t;
    EXPECT_DOUBLE_EQ(SgdRegressor::InvscalingLearningRate(0.3, 0.4, t),
                     0.3 / std::pow(static_cast<double>(t), 0.4));
    reg.PartialFit(Eigen::Vector2d(1.0, -1.0), 0.5);
  }
  EXPECT_DOUBLE_EQ(SgdRegressor::InvscalingLearningRate(0.01, 0.0, 1000.0), 0.01);
}

TEST(SgdRegressorTest, PartialFitOnStreamEqualsDocumentedUpdateRuleStepByStep) {
  // Independent re-statement of the documented rule, applied beside the regressor.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  SgdRegressorConfig cfg;
  cfg.alpha = 0.05;
  cfg.eta0 = 0.1;
  cfg.power_t = 0.3;
  SgdRegressor reg(4, cfg);
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  double b = 0.0;
  for (int t = 1; t <= 200; ++t) {
    Eigen::Vector4d x(uni(rng), uni(rng), uni(rng), uni(rng));
    const double y = 2.0 * x(0) - x(2) + uni(rng);
    const double eta = cfg.eta0 / std::pow(t, cfg.power_t);
    const double g = w.dot(x) + b - y;
    w = std::max(0.0, 1.0 - eta * cfg.alpha) * w - eta * g * x;
    b -= eta * g;
    reg.PartialFit(x, y);
    ASSERT_LT((reg.coef() - w).cwiseAbs().maxCoeff(), 1e-14) << "t = " << t;
    ASSERT_NEAR(reg.intercept(), b, 1e-14) << "t = " << t;
  }
  EXPECT_NEAR(reg.Predict(Eigen::Vector4d(1, 2, 3, 4)), w.dot(Eigen::Vector4d(1, 2, 3, 4)) + b,
              1e-13);
}

TEST(SgdRegressorTest, FitInterceptFalseKeepsInterceptAtZero) {
  SgdRegressorConfig cfg;
  cfg.fit_intercept = false;
  SgdRegressor reg(1, cfg);
  for (int i = 0; i < 10; ++i) reg.PartialFit(Eigen::VectorXd::Constant(1, 1.0), 5.0);
  EXPECT_EQ(reg.intercept(), 0.0);
  EXPECT_GT(reg.coef()(0), 0.0);
}

TEST(SgdRegressorTest, BatchPartialFitEqualsRowByRow) {
  Eigen::MatrixXd X(3, 2);
  X << 1, 2, -1, 0.5, 3, -2;
  const Eigen::Vector3d y(1, -1, 2);
  SgdRegressor a(2, {}), b(2, {});
  a.PartialFit(X, y);
  for (int i = 0; i < 3; ++i) b.PartialFit(X.row(i).transpose(), y(i));
  EXPECT_EQ(a.coef(), b.coef());
  EXPECT_EQ(a.intercept(), b.intercept());
  EXPECT_EQ(a.t(), 4.0);
}

TEST(SgdRegressorTest, ResetReturnsToInitialState) {
  SgdRegressor reg(2, {});
  reg.PartialFit(Eigen::Vector2d(1, 1), 3.0);
  reg.Reset();
  EXPECT_TRUE(reg.coef().isZero());
  EXPECT_EQ(reg.intercept(), 0.0);
  EXPECT_EQ(reg.t(), 1.0);
  EXPECT_EQ(reg.samples_seen(), 0);
}

TEST(SgdRegressorTest, DivergenceThrowsAndKeepsPreviousState) {
  SgdRegressorConfig cfg;
  cfg.eta0 = 1.0;
  cfg.power_t = 0.0;
  SgdRegressor reg(1, cfg);
  // p − y is clipped to ±1e12 (sklearn's MAX_DLOSS), so the update η · 1e12 · x overflows only
  // for enormous x.
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1e300);
  bool diverged = false;
  Eigen::VectorXd before;
  for (int i = 0; i < 10 && !diverged; ++i) {
    before = reg.coef();
    try {
      reg.PartialFit(x, 1.0);
    } catch (const SgdDivergedError&) {
      diverged = true;
    }
  }
  ASSERT_TRUE(diverged);
  EXPECT_EQ(reg.coef(), before);
  EXPECT_TRUE(reg.coef().allFinite());
}

TEST(SgdRegressorTest, ConfigValidateThrowsPerPrecondition) {
  SgdRegressorConfig c;
  c.alpha = -1.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.alpha = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.eta0 = 0.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.power_t = -0.1;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  EXPECT_NO_THROW(SgdRegressorConfig{}.Validate());
}

TEST(SgdRegressorTest, ThrowsOnBadArguments) {
  EXPECT_THROW(SgdRegressor(0, {}), std::invalid_argument);
  SgdRegressorConfig bad;
  bad.eta0 = -1.0;
  EXPECT_THROW(SgdRegressor(2, bad), std::invalid_argument);
  EXPECT_THROW(SgdRegressor::InvscalingLearningRate(0.1, 0.25, 0.5), std::invalid_argument);
  SgdRegressor reg(2, {});
  EXPECT_THROW(reg.PartialFit(Eigen::Vector3d(1, 2, 3), 0.0), std::invalid_argument);
  EXPECT_THROW(reg.PartialFit(Eigen::Vector2d(1, NAN), 0.0), std::invalid_argument);
  EXPECT_THROW(reg.PartialFit(Eigen::Vector2d(1, 2), NAN), std::invalid_argument);
  EXPECT_THROW(reg.Predict(Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  Eigen::MatrixXd X(2, 3);
  X.setOnes();
  EXPECT_THROW(reg.PartialFit(X, Eigen::Vector2d(1, 2)), std::invalid_argument);
  Eigen::MatrixXd X2 = Eigen::MatrixXd::Ones(2, 2);
  EXPECT_THROW(reg.PartialFit(X2, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  X2(1, 1) = INFINITY;
  EXPECT_THROW(reg.PartialFit(X2, Eigen::Vector2d(1, 2)), std::invalid_argument);
  EXPECT_EQ(reg.samples_seen(), 0);  // nothing was fitted by the rejected calls
}

}  // namespace
}  // namespace skyshield::learning
