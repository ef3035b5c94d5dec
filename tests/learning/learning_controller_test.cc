#include "learning/learning_controller.h"

#include <random>

#include <gtest/gtest.h>

#include "synthetic_flight.h"

namespace skyshield::learning {
namespace {

const Input kHover(testing::kMassKg* testing::kGravity, 0.0, 0.0);
const Input kUMin(0.0, -0.35, -0.35);
const Input kUMax(0.556, 0.35, 0.35);

LearningControllerConfig Config() {
  LearningControllerConfig c;
  c.policy = GaussianMlpConfig::ForInputBox(kHover, kUMin, kUMax);
  return c;
}

// The teacher: a fixed stabilizing linear gain, u^r = clip(u_hover − K e, U) (stands in for LQR).
Input Teacher(const State& e) {
  const Input u = kHover - testing::TeacherGain() * e;
  return u.cwiseMax(kUMin).cwiseMin(kUMax);
}

State RandomError(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> pos(-0.3, 0.3), vel(-0.3, 0.3);
  State e;
  for (int i = 0; i < 3; ++i) e(i) = pos(*rng);
  for (int i = 3; i < 6; ++i) e(i) = vel(*rng);
  return e;
}

double HeldOutError(const LearningController& c, const std::vector<State>& held_out) {
  double sum = 0.0;
  for (const State& e : held_out) sum += (c.policy().Mean(e) - Teacher(e)).norm();
  return sum / held_out.size();
}

// Figures: errors uniform in ±0.3 m, ±0.3 m/s; the mean ‖μ(e) − u^r(e)‖ over 300 held-out errors
// falls from 0.123 to 0.0065 (19×) after 10000 training steps with the default sizes (6-64-64-3)
// and Adam at 1e-3 (what remains is mostly Adam's step-size jitter); asserted: at least 10×.
TEST(LearningControllerTest, ImitationOfLinearTeacherConverges) {
  LearningController c(Config());
  std::mt19937_64 rng(17);
  std::vector<State> held_out;
  for (int i = 0; i < 300; ++i) held_out.push_back(RandomError(&rng));
  const double before = HeldOutError(c, held_out);
  const State goal = State::Zero();
  for (int step = 0; step < 10000; ++step) {
    const State x = RandomError(&rng);
    const ActionProposal p = c.Propose(x, goal);
    ASSERT_TRUE(c.Learn(p, Teacher(p.error), true));
  }
  const double after = HeldOutError(c, held_out);
  RecordProperty("held_out_error_before", std::to_string(before));
  RecordProperty("held_out_error_after", std::to_string(after));
  EXPECT_LT(after, before / 10.0) << before << " -> " << after;
  EXPECT_EQ(c.trained_steps(), 10000);
  EXPECT_EQ(c.skipped_steps(), 0);
  // The exploration noise shrinks as the loss is minimized through the sample.
  EXPECT_LT(c.policy().Std().maxCoeff(), std::exp(-3.0));
}

TEST(LearningControllerTest, SkippedStepLeavesWeightsAndOptimizerUnchanged) {
  LearningController c(Config());
  const ActionProposal p = c.Propose(State::Constant(0.2), State::Zero());
  const Eigen::VectorXd theta = c.policy().parameters();
  EXPECT_FALSE(c.Learn(p, Teacher(p.error), false));
  EXPECT_EQ(c.policy().parameters(), theta);
  EXPECT_EQ(c.optimizer().step(), 0u);
  EXPECT_EQ(c.skipped_steps(), 1);
  EXPECT_EQ(c.trained_steps(), 0);
  EXPECT_TRUE(c.Learn(p, Teacher(p.error), true));
  EXPECT_NE(c.policy().parameters(), theta);
  EXPECT_EQ(c.optimizer().step(), 1u);
  EXPECT_EQ(c.trained_steps(), 1);
  EXPECT_FALSE(std::isnan(c.last_loss()));
}

TEST(LearningControllerTest, ProposalIsMeanPlusStdTimesSeededNoise) {
  LearningController a(Config()), b(Config());
  LearningControllerConfig other = Config();
  other.sampling_seed = 99;
  LearningController d(other);
  const State x = (State() << 0.1, -0.2, 0.05, 0.0, 0.3, -0.1).finished();
  const State g = State::Constant(0.05);
  const ActionProposal pa = a.Propose(x, g), pb = b.Propose(x, g), pd = d.Propose(x, g);
  EXPECT_EQ(pa.error, x - g);
  EXPECT_EQ(pa.action, pa.mean + pa.std.cwiseProduct(pa.epsilon));
  EXPECT_EQ(pa.mean, a.policy().Mean(x - g));
  EXPECT_EQ(pa.epsilon, pb.epsilon);
  EXPECT_NE(pa.epsilon, pd.epsilon);
}

TEST(LearningControllerTest, SampledNoiseIsStandardNormal) {
  LearningController c(Config());
  Eigen::VectorXd z(3 * 20000);
  for (int i = 0; i < 20000; ++i) z.segment<3>(3 * i) = c.Propose(State::Zero(), State::Zero()).epsilon;
  const double mean = z.mean();
  const double var = (z.array() - mean).square().mean();
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(var, 1.0, 0.03);
}

TEST(LearningControllerTest, ThrowsOnNonFiniteInputsWithoutSideEffects) {
  LearningController c(Config()), twin(Config());
  EXPECT_THROW(c.Propose(State::Constant(NAN), State::Zero()), std::invalid_argument);
  EXPECT_THROW(c.Propose(State::Zero(), State::Constant(INFINITY)), std::invalid_argument);
  const ActionProposal p = c.Propose(State::Zero(), State::Zero());
  EXPECT_EQ(p.epsilon, twin.Propose(State::Zero(), State::Zero()).epsilon);  // RNG not advanced
  EXPECT_THROW(c.Learn(p, Input(NAN, 0, 0), true), std::invalid_argument);
  EXPECT_THROW(c.Learn(p, Input(NAN, 0, 0), false), std::invalid_argument);
  ActionProposal bad = p;
  bad.epsilon(1) = NAN;
  EXPECT_THROW(c.Learn(bad, Input::Zero(), true), std::invalid_argument);
  EXPECT_EQ(c.trained_steps() + c.skipped_steps(), 0);
  LearningControllerConfig cfg = Config();
  cfg.adam.beta1 = 1.0;
  EXPECT_THROW(LearningController{cfg}, std::invalid_argument);
  cfg = Config();
  cfg.policy.hidden_sizes = {0};
  EXPECT_THROW(LearningController{cfg}, std::invalid_argument);
}

TEST(AdamOptimizerTest, FirstStepMovesEachParameterByLearningRate) {
  // m̂ = g, v̂ = g² on the first step, so θ moves by α g / (|g| + ε) ≈ α sign(g).
  AdamOptimizer adam(3, {});
  Eigen::VectorXd theta = Eigen::Vector3d(1.0, 2.0, 3.0);
  adam.Step(Eigen::Vector3d(0.5, -2.0, 0.0), &theta);
  EXPECT_NEAR(theta(0), 1.0 - 1e-3, 1e-10);
  EXPECT_NEAR(theta(1), 2.0 + 1e-3, 1e-10);
  EXPECT_EQ(theta(2), 3.0);
  EXPECT_EQ(adam.step(), 1u);
}

TEST(AdamOptimizerTest, MatchesAlgorithmOneOverSeveralSteps) {
  AdamConfig cfg;
  cfg.learning_rate = 0.01;
  AdamOptimizer adam(2, cfg);
  Eigen::VectorXd theta = Eigen::Vector2d(0.5, -0.5);
  Eigen::Vector2d m = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero(), th = theta;
  for (int t = 1; t <= 20; ++t) {
    const Eigen::Vector2d g(std::sin(t), std::cos(3.0 * t));
    adam.Step(g, &theta);
    m = 0.9 * m + 0.1 * g;
    v = 0.999 * v + 0.001 * g.cwiseAbs2();
    const Eigen::Vector2d mh = m / (1 - std::pow(0.9, t)), vh = v / (1 - std::pow(0.999, t));
    th = th.array() - 0.01 * mh.array() / (vh.array().sqrt() + 1e-8);
    ASSERT_LT((theta - th).cwiseAbs().maxCoeff(), 1e-14) << t;
  }
}

TEST(AdamOptimizerTest, ThrowsPerPrecondition) {
  AdamConfig c;
  c.learning_rate = 0.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.beta1 = -0.1;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.beta2 = 1.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = {};
  c.epsilon = 0.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  EXPECT_THROW(AdamOptimizer(0, {}), std::invalid_argument);
  AdamOptimizer adam(2, {});
  Eigen::VectorXd theta = Eigen::Vector2d::Zero();
  EXPECT_THROW(adam.Step(Eigen::Vector3d::Zero(), &theta), std::invalid_argument);
  EXPECT_THROW(adam.Step(Eigen::Vector2d(NAN, 0), &theta), std::invalid_argument);
  EXPECT_EQ(adam.step(), 0u);
  EXPECT_THROW(adam.SetState(1, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(adam.SetState(1, Eigen::Vector2d::Zero(), Eigen::Vector2d(-1, 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::learning
