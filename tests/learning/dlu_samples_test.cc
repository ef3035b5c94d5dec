#include "learning/dlu_samples.h"

#include <cmath>

#include <gtest/gtest.h>

#include "learning/disturbance_learning_unit.h"

namespace skyshield::learning {
namespace {

// Hand-built history: A_d = I, B_d = 0, so w_t = x_{t+1} − x_t exactly.
// x_t(j) = 100 j + (j + 1) t²  ⇒  w_t(j) = (j + 1)(2t + 1);  u_t = [t, 10 + t, 20 + t].
State X(int t) {
  State x;
  for (int j = 0; j < 6; ++j) x(j) = 100.0 * j + (j + 1) * t * t;
  return x;
}
Input U(int t) { return Input(t, 10.0 + t, 20.0 + t); }

ExperienceLog MakeLog(int states) {
  ExperienceLog log(16, Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Zero(6, 3),
                    Input::Zero());
  for (int t = 0; t < states; ++t) log.Append(X(t), t > 0 ? U(t - 1) : Input::Zero());
  return log;
}

// Paper eq. (16) written out by hand for N = 2, dimension 4 (vy), at time t:
// [x_{t−2}, x_{t−1}, x_t, u_{t−2}, u_{t−1}, μ(w_{t−2}, w_{t−1}), σ(w_{t−2}, w_{t−1})].
Eigen::VectorXd ExpectedFeatures(int t) {
  Eigen::VectorXd f(26);
  f << X(t - 2), X(t - 1), X(t), U(t - 2), U(t - 1), 0.0, 0.0;
  const double wa = 5.0 * (2 * (t - 2) + 1), wb = 5.0 * (2 * (t - 1) + 1);
  f(24) = 0.5 * (wa + wb);
  f(25) = 0.5 * std::abs(wa - wb);
  return f;
}

TEST(DluSamplesTest, FeatureCountIsPaperSize) {
  EXPECT_EQ(DluFeatureCount(1), 9 + 8);
  EXPECT_EQ(DluFeatureCount(10), 98);  // (6 + 3)·10 + 6 + 2
  EXPECT_THROW(DluFeatureCount(0), std::invalid_argument);
}

TEST(DluSamplesTest, MomentsArePopulationMeanAndStd) {
  const DisturbanceMoments m = ComputeDisturbanceMoments(Eigen::RowVector4d(1, 2, 3, 4));
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std, std::sqrt(1.25));
  EXPECT_THROW(ComputeDisturbanceMoments(Eigen::RowVectorXd()), std::invalid_argument);
}

TEST(DluSamplesTest, CurrentFeaturesHavePaperContentForHandBuiltHistory) {
  const ExperienceLog log = MakeLog(5);  // x_0 … x_4, T = 4
  Eigen::VectorXd f;
  ASSERT_TRUE(BuildCurrentDluFeatures(log, 2, 4, &f));
  ASSERT_EQ(f.size(), DluFeatureCount(2));
  EXPECT_EQ(f, ExpectedFeatures(4));
  // μ, σ of w_2(4) = 25 and w_3(4) = 35.
  EXPECT_DOUBLE_EQ(f(24), 30.0);
  EXPECT_DOUBLE_EQ(f(25), 5.0);
}

TEST(DluSamplesTest, TrainableSampleIsTheOneTakenNStepsAgoWithFutureTarget) {
  const ExperienceLog log = MakeLog(5);
  Eigen::VectorXd f;
  DisturbanceMoments target;
  ASSERT_TRUE(BuildTrainableDluSample(log, 2, 4, &f, &target));
  EXPECT_EQ(f, ExpectedFeatures(2));  // taken at t = T − N = 2
  // Eq. (17): moments of w_2(4) = 25, w_3(4) = 35, the two disturbances after t = 2.
  EXPECT_DOUBLE_EQ(target.mean, 30.0);
  EXPECT_DOUBLE_EQ(target.std, 5.0);
  // Not before 2N + 1 states.
  EXPECT_FALSE(BuildTrainableDluSample(MakeLog(4), 2, 4, &f, &target));
  EXPECT_FALSE(BuildCurrentDluFeatures(MakeLog(2), 2, 4, &f));
  EXPECT_TRUE(BuildCurrentDluFeatures(MakeLog(3), 2, 4, &f));
}

TEST(DluSamplesTest, UnitTrainsOnExactlyThatSample) {
  DluConfig cfg;
  cfg.horizon = 2;
  cfg.learned_dimensions = {4};
  cfg.log_capacity = 16;
  cfg.center_targets = false;  // the plain standardizer + SGDRegressor pipeline
  DisturbanceLearningUnit dlu(cfg, Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Zero(6, 3),
                              Input::Zero());
  for (int t = 0; t < 5; ++t) {
    dlu.Observe(X(t), t > 0 ? U(t - 1) : Input::Zero());
    EXPECT_EQ(dlu.feature_scaler(4).n_samples_seen(), t < 4 ? 0 : 1) << t;
  }
  // After one sample the standardizer's mean is that sample.
  EXPECT_EQ(dlu.feature_scaler(4).mean(), ExpectedFeatures(2));
  EXPECT_EQ(dlu.mean_model(4).samples_seen(), 1);
  EXPECT_EQ(dlu.std_model(4).samples_seen(), 1);
  // First sample: standardized features are all 0, so only the intercept moves: b = η₀ · target.
  EXPECT_DOUBLE_EQ(dlu.mean_model(4).intercept(), cfg.sgd.eta0 * 30.0);
  EXPECT_DOUBLE_EQ(dlu.std_model(4).intercept(), cfg.sgd.eta0 * 5.0);
  // With centred targets the first target equals its running mean, so nothing moves, and the
  // prediction is that mean.
  cfg.center_targets = true;
  DisturbanceLearningUnit centred(cfg, Eigen::MatrixXd::Identity(6, 6),
                                  Eigen::MatrixXd::Zero(6, 3), Input::Zero());
  for (int t = 0; t < 5; ++t) centred.Observe(X(t), t > 0 ? U(t - 1) : Input::Zero());
  EXPECT_EQ(centred.mean_model(4).intercept(), 0.0);
  EXPECT_TRUE(centred.mean_model(4).coef().isZero());
}

TEST(DluSamplesTest, ThrowsOnBadWindows) {
  Eigen::VectorXd f;
  const Eigen::MatrixXd s = Eigen::MatrixXd::Zero(6, 3), u = Eigen::MatrixXd::Zero(3, 2),
                        w = Eigen::MatrixXd::Zero(6, 2);
  EXPECT_NO_THROW(BuildDluFeatures(s, u, w, 0, &f));
  EXPECT_THROW(BuildDluFeatures(s, u, w, 6, &f), std::invalid_argument);
  EXPECT_THROW(BuildDluFeatures(s, u, w, -1, &f), std::invalid_argument);
  EXPECT_THROW(BuildDluFeatures(Eigen::MatrixXd::Zero(6, 2), u, w, 0, &f), std::invalid_argument);
  EXPECT_THROW(BuildDluFeatures(s, u, Eigen::MatrixXd::Zero(6, 3), 0, &f), std::invalid_argument);
  EXPECT_THROW(BuildDluFeatures(s, Eigen::MatrixXd::Zero(2, 2), w, 0, &f), std::invalid_argument);
  EXPECT_THROW(BuildDluTarget(Eigen::MatrixXd::Zero(6, 0), 0), std::invalid_argument);
  EXPECT_THROW(BuildDluTarget(w, 7), std::invalid_argument);
  const ExperienceLog log = MakeLog(5);
  DisturbanceMoments t;
  EXPECT_THROW(BuildCurrentDluFeatures(log, 0, 0, &f), std::invalid_argument);
  EXPECT_THROW(BuildTrainableDluSample(log, 0, 0, &f, &t), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
