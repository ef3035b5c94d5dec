#include "learning/experience_log.h"

#include <gtest/gtest.h>

namespace skyshield::learning {
namespace {

// A_d, B_d of an arbitrary (non-physical) model, so the disturbance formula is exercised fully.
struct Model {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6, 6) + 0.1 * Eigen::MatrixXd::Ones(6, 6);
  Eigen::MatrixXd B = Eigen::MatrixXd::Constant(6, 3, 0.2);
  Input u_hover = Input(0.3, 0.0, 0.0);
};

State S(double v) { return State::Constant(v); }

TEST(ExperienceLogTest, DisturbanceIsStateMinusLinearPrediction) {
  Model m;
  ExperienceLog log(8, m.A, m.B, m.u_hover);
  const State x0 = (State() << 1, 2, 3, 4, 5, 6).finished();
  const State x1 = (State() << 2, 1, 0, -1, 3, 2).finished();
  const Input u0(0.5, 0.1, -0.2);
  EXPECT_FALSE(log.Append(x0, Input::Constant(123.0)));  // first input is ignored
  EXPECT_EQ(log.num_disturbances(), 0);
  EXPECT_TRUE(log.Append(x1, u0));
  const State expected = x1 - (m.A * x0 + m.B * (u0 - m.u_hover));
  EXPECT_LT((log.Disturbances(1).col(0) - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(log.Inputs(1).col(0), u0);
  EXPECT_EQ(log.States(2).col(0), x0);
  EXPECT_EQ(log.States(2).col(1), x1);
  EXPECT_EQ(log.NewestState(), x1);
}

TEST(ExperienceLogTest, WindowsAreOldestFirstAndWrapAround) {
  Model m;
  ExperienceLog log(5, m.A, m.B, m.u_hover);
  for (int t = 0; t < 13; ++t) log.Append(S(t), Input::Constant(100.0 + t));
  EXPECT_EQ(log.num_states(), 5);
  EXPECT_EQ(log.num_disturbances(), 4);
  EXPECT_EQ(log.total_disturbances(), 12);
  const auto states = log.States(5);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(states(0, c), 8.0 + c);
  // Input u_t was given with x_{t+1}: the newest input is u_11 = 100 + 12.
  const auto inputs = log.Inputs(3, 1);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(inputs(0, c), 100.0 + 9 + c);
  EXPECT_EQ(log.States(2, 3)(0, 1), 9.0);
}

TEST(ExperienceLogTest, ClearForgetsHistoryButNotTotal) {
  Model m;
  ExperienceLog log(4, m.A, m.B, m.u_hover);
  log.Append(S(0), Input::Zero());
  log.Append(S(1), Input::Zero());
  log.Clear();
  EXPECT_EQ(log.num_states(), 0);
  EXPECT_FALSE(log.Append(S(5), Input::Zero()));
  EXPECT_EQ(log.total_disturbances(), 1);
}

TEST(ExperienceLogTest, RejectsNonFiniteWithoutRecording) {
  Model m;
  ExperienceLog log(4, m.A, m.B, m.u_hover);
  log.Append(S(0), Input::Zero());
  State bad = S(1);
  bad(2) = NAN;
  EXPECT_THROW(log.Append(bad, Input::Zero()), std::invalid_argument);
  EXPECT_THROW(log.Append(S(1), Input(INFINITY, 0, 0)), std::invalid_argument);
  EXPECT_EQ(log.num_states(), 1);
  EXPECT_EQ(log.num_disturbances(), 0);
  // Finite, but the disturbance overflows: A_d x_prev = 1.6 · 1.5e308 = ∞.
  ExperienceLog huge(4, m.A, m.B, m.u_hover);
  huge.Append(S(1.5e308), Input::Zero());
  EXPECT_THROW(huge.Append(S(0), Input::Zero()), std::invalid_argument);
  EXPECT_EQ(huge.num_states(), 1);
}

TEST(ExperienceLogTest, ThrowsOnBadConstructionAndWindows) {
  Model m;
  EXPECT_THROW(ExperienceLog(1, m.A, m.B, m.u_hover), std::invalid_argument);
  EXPECT_THROW(ExperienceLog(4, Eigen::MatrixXd::Identity(5, 5), m.B, m.u_hover),
               std::invalid_argument);
  EXPECT_THROW(ExperienceLog(4, m.A, Eigen::MatrixXd::Zero(6, 2), m.u_hover),
               std::invalid_argument);
  Eigen::MatrixXd A_nan = m.A;
  A_nan(0, 0) = NAN;
  EXPECT_THROW(ExperienceLog(4, A_nan, m.B, m.u_hover), std::invalid_argument);
  ExperienceLog log(4, m.A, m.B, m.u_hover);
  EXPECT_THROW(log.NewestState(), std::out_of_range);
  EXPECT_THROW(log.DisturbanceFor(S(0), Input::Zero()), std::logic_error);
  log.Append(S(0), Input::Zero());
  log.Append(S(1), Input::Zero());
  EXPECT_THROW(log.States(3), std::out_of_range);
  EXPECT_THROW(log.States(1, 2), std::out_of_range);
  EXPECT_THROW(log.States(-1), std::out_of_range);
  EXPECT_THROW(log.Inputs(2), std::out_of_range);
  EXPECT_THROW(log.Disturbances(1, 1), std::out_of_range);
}

}  // namespace
}  // namespace skyshield::learning
