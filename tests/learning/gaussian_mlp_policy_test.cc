#include "learning/gaussian_mlp_policy.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

GaussianMlpConfig SmallConfig() {
  GaussianMlpConfig c;
  c.hidden_sizes = {7, 5};
  c.initial_log_std = Input(-1.0, -2.0, -1.5);
  c.init_seed = 3;
  return c;
}

TEST(GaussianMlpPolicyTest, LayerShapesAndParameterCount) {
  const GaussianMlpPolicy p(SmallConfig());
  EXPECT_EQ(p.layer_sizes(), (std::vector<int>{6, 7, 5, 3}));
  EXPECT_EQ(p.parameter_count(), (6 * 7 + 7) + (7 * 5 + 5) + (5 * 3 + 3) + 3);
  EXPECT_EQ(p.LogStd(), Input(-1.0, -2.0, -1.5));
}

TEST(GaussianMlpPolicyTest, GradientAgreesWithCentralFiniteDifferences) {
  GaussianMlpPolicy p(SmallConfig());
  // Move away from the near-zero output layer so every term of the gradient matters.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 0.5);
  Eigen::VectorXd theta = p.parameters();
  for (Eigen::Index i = 0; i < theta.size() - 3; ++i) theta(i) += normal(rng);
  p.set_parameters(theta);
  for (int trial = 0; trial < 5; ++trial) {
    State e;
    for (int i = 0; i < 6; ++i) e(i) = normal(rng);
    const Input eps(normal(rng), normal(rng), normal(rng));
    const Input teacher = Input(0.3, 0.05, -0.1) + Input(normal(rng), normal(rng), normal(rng)) * 0.1;
    Eigen::VectorXd grad;
    p.ImitationLossAndGradient(e, eps, teacher, &grad);
    ASSERT_EQ(grad.size(), p.parameter_count());
    GaussianMlpPolicy q = p;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd tp = p.parameters(), tm = p.parameters();
      tp(i) += h;
      tm(i) -= h;
      q.set_parameters(tp);
      const double lp = q.ImitationLossAndGradient(e, eps, teacher, nullptr).loss;
      q.set_parameters(tm);
      const double lm = q.ImitationLossAndGradient(e, eps, teacher, nullptr).loss;
      const double fd = (lp - lm) / (2 * h);
      worst = std::max(worst, std::abs(fd - grad(i)) / std::max(1.0, std::abs(fd)));
    }
    EXPECT_LT(worst, 1e-6) << "trial " << trial;
  }
}

TEST(GaussianMlpPolicyTest, LossIsDistanceFromSampleAndMeanIsScaledIntoRange) {
  const GaussianMlpConfig c = GaussianMlpConfig::ForInputBox(
      Input(0.314, 0.0, 0.0), Input(0.0, -0.35, -0.35), Input(0.55, 0.35, 0.35));
  EXPECT_DOUBLE_EQ(c.action_half_range(0), 0.55 - 0.314);
  GaussianMlpPolicy p(c);
  Eigen::VectorXd theta = p.parameters();
  theta.head(theta.size() - 3) *= 300.0;  // saturate the tanh outputs
  p.set_parameters(theta);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    State e;
    for (int j = 0; j < 6; ++j) e(j) = normal(rng);
    const Input mu = p.Mean(e);
    EXPECT_TRUE(((mu - c.action_center).cwiseAbs().array() <= c.action_half_range.array()).all());
    const Input eps(1.0, -0.5, 2.0);
    const ImitationLoss l = p.ImitationLossAndGradient(e, eps, Input(0.3, 0.1, 0.0), nullptr);
    EXPECT_EQ(l.mean, mu);
    EXPECT_EQ(l.action, p.Action(e, eps));
    EXPECT_NEAR(l.loss, (Input(0.3, 0.1, 0.0) - l.action).norm(), 1e-15);
  }
  // With the initial (tiny) output layer the mean is ≈ hover.
  const GaussianMlpPolicy fresh(c);
  EXPECT_LT((fresh.Mean(State::Constant(0.5)) - c.action_center).norm(), 0.01);
}

TEST(GaussianMlpPolicyTest, ZeroLossGivesZeroGradientAndClampKeepsLogStdInRange) {
  GaussianMlpPolicy p(SmallConfig());
  const State e = State::Constant(0.1);
  const Input eps(0.3, -0.2, 0.1);
  Eigen::VectorXd grad;
  const ImitationLoss l = p.ImitationLossAndGradient(e, eps, p.Action(e, eps), &grad);
  EXPECT_EQ(l.loss, 0.0);
  EXPECT_TRUE(grad.isZero());
  Eigen::VectorXd theta = p.parameters();
  theta.tail(3) << -100.0, 0.0, 100.0;
  p.set_parameters(theta);
  p.ClampLogStd();
  EXPECT_EQ(p.LogStd(), Input(-7.0, 0.0, 1.0));
}

TEST(GaussianMlpPolicyTest, SameSeedSameWeightsOtherSeedOtherWeights) {
  GaussianMlpConfig c = SmallConfig();
  EXPECT_EQ(GaussianMlpPolicy(c).parameters(), GaussianMlpPolicy(c).parameters());
  c.init_seed = 4;
  EXPECT_NE(GaussianMlpPolicy(c).parameters(), GaussianMlpPolicy(SmallConfig()).parameters());
}

TEST(GaussianMlpPolicyTest, ConfigValidateThrowsPerPrecondition) {
  const auto expect_bad = [](auto mutate) {
    GaussianMlpConfig c;
    mutate(&c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
  };
  expect_bad([](GaussianMlpConfig* c) { c->hidden_sizes.clear(); });
  expect_bad([](GaussianMlpConfig* c) { c->hidden_sizes = {4, 0}; });
  expect_bad([](GaussianMlpConfig* c) { c->action_center(0) = NAN; });
  expect_bad([](GaussianMlpConfig* c) { c->action_half_range(1) = 0.0; });
  expect_bad([](GaussianMlpConfig* c) { c->log_std_min = 2.0; });
  expect_bad([](GaussianMlpConfig* c) { c->initial_log_std(2) = 5.0; });
  EXPECT_NO_THROW(GaussianMlpConfig{}.Validate());
  EXPECT_THROW(GaussianMlpConfig::ForInputBox(Input(0.6, 0, 0), Input(0, -1, -1), Input(0.5, 1, 1)),
               std::invalid_argument);
  EXPECT_THROW(GaussianMlpConfig::ForInputBox(Input(NAN, 0, 0), Input(0, -1, -1), Input(0.5, 1, 1)),
               std::invalid_argument);
}

TEST(GaussianMlpPolicyTest, ThrowsOnBadArguments) {
  GaussianMlpConfig bad;
  bad.hidden_sizes = {};
  EXPECT_THROW(GaussianMlpPolicy{bad}, std::invalid_argument);
  GaussianMlpPolicy p(SmallConfig());
  EXPECT_THROW(p.set_parameters(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Eigen::VectorXd theta = p.parameters();
  theta(0) = NAN;
  EXPECT_THROW(p.set_parameters(theta), std::invalid_argument);
  EXPECT_THROW(p.ImitationLossAndGradient(State::Constant(NAN), Input::Zero(), Input::Zero(),
                                          nullptr),
               std::invalid_argument);
  EXPECT_THROW(p.ImitationLossAndGradient(State::Zero(), Input(INFINITY, 0, 0), Input::Zero(),
                                          nullptr),
               std::invalid_argument);
  EXPECT_THROW(p.ImitationLossAndGradient(State::Zero(), Input::Zero(), Input(0, NAN, 0),
                                          nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
