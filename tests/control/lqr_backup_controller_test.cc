#include "control/lqr_backup_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"

namespace skyshield::control {
namespace {

using dynamics::DiscreteLinearModel;
using dynamics::Input;
using dynamics::QuadrotorParams;
using dynamics::State;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.02;  // 50 Hz control (DESIGN §2)

LqrBackupController DefaultController(const QuadrotorParams& p = {}) {
  return LqrBackupController(dynamics::DiscretizeHoverModel(p, kDt), p, LqrWeights::Default(p));
}

State RandomState(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> uni(-scale, scale);
  State s;
  for (int i = 0; i < 6; ++i) s(i) = uni(rng);
  return s;
}

TEST(LqrWeightsTest, DefaultIsBrysonsRuleWithTheDocumentedMaxima) {
  const QuadrotorParams p;
  const LqrWeights w = LqrWeights::Default(p);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(w.q_diag(i), 1.0 / (0.2 * 0.2));
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(w.q_diag(i), 1.0 / (0.5 * 0.5));
  const double thrust_dev = p.thrust_max_n - p.HoverThrustN();  // smaller than m g − 0 here
  EXPECT_DOUBLE_EQ(w.r_diag(0), 1.0 / (thrust_dev * thrust_dev));
  EXPECT_DOUBLE_EQ(w.r_diag(1), 1.0 / (0.35 * 0.35));
  EXPECT_DOUBLE_EQ(w.r_diag(2), 1.0 / (0.35 * 0.35));
  EXPECT_NO_THROW(w.Validate());
}

TEST(LqrWeightsTest, DefaultUsesTheSmallerSideOfTheThrustRange) {
  QuadrotorParams p;
  p.thrust_max_n = 1.0;  // now m g − thrust_min (0.314 N) is the smaller side
  EXPECT_DOUBLE_EQ(LqrWeights::Default(p).r_diag(0), 1.0 / (p.HoverThrustN() * p.HoverThrustN()));
}

TEST(LqrBackupControllerTest, GainIsThreeBySixAndClosedLoopIsStable) {
  const LqrBackupController c = DefaultController();
  ASSERT_EQ(c.gain().rows(), 3);
  ASSERT_EQ(c.gain().cols(), 6);
  const DiscreteLinearModel d = dynamics::DiscretizeHoverModel({}, kDt);
  const Eigen::MatrixXd closed = d.A_d - d.B_d * c.gain();
  EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(closed, false).eigenvalues().cwiseAbs().maxCoeff(),
            1.0);
}

TEST(LqrBackupControllerTest, DefaultClosedLoopHasRealPolesOnly) {
  // No overshoot: every eigenvalue of A_d − B_d K is real and in (0, 1). As continuous-time
  // equivalents s = ln(λ)/dt the horizontal axes have −2.72 and −6.30 rad/s (x and y alike) and
  // the vertical axis −2.54 and −14.91 rad/s (values from scipy, see the weights' documentation).
  const LqrBackupController c = DefaultController();
  const DiscreteLinearModel d = dynamics::DiscretizeHoverModel({}, kDt);
  const Eigen::VectorXcd eig =
      Eigen::EigenSolver<Eigen::MatrixXd>(d.A_d - d.B_d * c.gain(), false).eigenvalues();
  std::vector<double> s_rad_per_s;
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    EXPECT_LT(std::abs(eig(i).imag()), 1e-9) << eig(i);
    EXPECT_GT(eig(i).real(), 0.0) << eig(i);
    EXPECT_LT(eig(i).real(), 1.0) << eig(i);
    s_rad_per_s.push_back(std::log(eig(i).real()) / kDt);
  }
  std::sort(s_rad_per_s.begin(), s_rad_per_s.end());
  const std::vector<double> expected = {-14.906, -6.297, -6.297, -2.724, -2.724, -2.536};
  ASSERT_EQ(s_rad_per_s.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(s_rad_per_s[i], expected[i], 1e-2);
}

TEST(LqrBackupControllerTest, DefaultGoalStepOfTenCentimetresStaysUnclippedWithinHalfTheRange) {
  const QuadrotorParams p;
  const LqrBackupController c = DefaultController(p);
  const DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, kDt);
  const Eigen::Vector3d half_range =
      0.5 * p.DeviationInputUpper().cwiseMin(-p.DeviationInputLower());
  for (int axis = 0; axis < 3; ++axis) {
    State x = State::Zero();
    State goal = State::Zero();
    goal(axis) = 0.10;  // paper §IV-B: goals advance by 0.10 m
    double max_abs = 0.0;
    for (int t = 0; t < 500; ++t) {
      const Eigen::Vector3d unclipped = c.UnclippedDeviationInput(x, goal);
      const Eigen::Vector3d clipped = c.DeviationInput(x, goal);
      EXPECT_EQ(unclipped, clipped) << "axis " << axis << " t " << t;
      EXPECT_TRUE((unclipped.cwiseAbs().array() <= half_range.array()).all())
          << "axis " << axis << " t " << t << ": " << unclipped.transpose();
      max_abs = std::max(max_abs, unclipped.cwiseAbs().maxCoeff());
      x = dynamics::PredictLinear(d, x, clipped);
    }
    EXPECT_LT((x - goal).norm(), 1e-6) << "axis " << axis;  // settled
    EXPECT_GT(max_abs, 0.0);
  }
}

TEST(LqrBackupControllerTest, DefaultGainToleratesAnUnmodelledAttitudeLag) {
  // Plant: the drone with first-order roll/pitch lag, φ̇ = (φ_cmd − φ)/τ, state [p v φ θ] (8).
  const QuadrotorParams p;
  const LqrBackupController c = DefaultController(p);
  for (double tau_s : {0.05, 0.1, 0.2, 0.3}) {
    dynamics::ContinuousLinearModel lag;
    lag.A = Eigen::MatrixXd::Zero(8, 8);
    lag.A.block<3, 3>(0, 3).setIdentity();
    lag.A(3, 7) = p.gravity_mps2;   // v̇_x = g θ
    lag.A(4, 6) = -p.gravity_mps2;  // v̇_y = −g φ
    lag.A(6, 6) = lag.A(7, 7) = -1.0 / tau_s;
    lag.B = Eigen::MatrixXd::Zero(8, 3);
    lag.B(5, 0) = 1.0 / p.mass_kg;
    lag.B(6, 1) = lag.B(7, 2) = 1.0 / tau_s;
    const DiscreteLinearModel d = dynamics::DiscretizeZeroOrderHold(lag, kDt);
    Eigen::MatrixXd K8 = Eigen::MatrixXd::Zero(3, 8);
    K8.leftCols(6) = c.gain();
    const double rho = Eigen::EigenSolver<Eigen::MatrixXd>(d.A_d - d.B_d * K8, false)
                           .eigenvalues()
                           .cwiseAbs()
                           .maxCoeff();
    EXPECT_LT(rho, 1.0) << "tau " << tau_s;
  }
}

TEST(LqrBackupControllerTest, UnclippedOutputIsMinusKTimesTheError) {
  const LqrBackupController c = DefaultController();
  std::mt19937 rng(5);
  int unclipped_seen = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const State x = RandomState(rng, 0.3);
    const State goal = x + RandomState(rng, 0.05);
    const Eigen::Vector3d expected = -c.gain() * (x - goal);
    EXPECT_LT((c.UnclippedDeviationInput(x, goal) - expected).norm(), 1e-14);
    const QuadrotorParams p;
    const bool inside = (expected.array() >= p.DeviationInputLower().array()).all() &&
                        (expected.array() <= p.DeviationInputUpper().array()).all();
    if (inside) {
      ++unclipped_seen;
      EXPECT_LT((c.DeviationInput(x, goal) - expected).norm(), 1e-14) << trial;
      EXPECT_LT((c.Command(x, goal) - (p.HoverInput() + expected)).norm(), 1e-14) << trial;
    }
  }
  EXPECT_GT(unclipped_seen, 100);
}

TEST(LqrBackupControllerTest, OutputIsAlwaysInsideU) {
  QuadrotorParams p;
  p.thrust_min_n = 0.05;
  const LqrBackupController c = DefaultController(p);
  std::mt19937 rng(17);
  int clipped_seen = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * (trial % 100) / 100.0);  // 1e-3 .. 1e3
    const State x = RandomState(rng, scale);
    const State goal = RandomState(rng, scale);
    const Input u = c.Command(x, goal);
    const Eigen::Vector3d du = c.DeviationInput(x, goal);
    EXPECT_TRUE((u.array() >= p.InputLower().array()).all() &&
                (u.array() <= p.InputUpper().array()).all())
        << u.transpose();
    EXPECT_TRUE((du.array() >= p.DeviationInputLower().array()).all() &&
                (du.array() <= p.DeviationInputUpper().array()).all())
        << du.transpose();
    EXPECT_LT((u - (p.HoverInput() + du)).cwiseAbs().maxCoeff(), 1e-15);
    if (c.UnclippedDeviationInput(x, goal) != du) ++clipped_seen;
  }
  EXPECT_GT(clipped_seen, 500);  // the clipping was exercised
}

TEST(LqrBackupControllerTest, AtTheGoalItCommandsHover) {
  const QuadrotorParams p;
  const LqrBackupController c = DefaultController(p);
  State goal;
  goal << 0.3, 1.2, 0.5, 0.0, 0.0, 0.0;
  EXPECT_EQ(c.DeviationInput(goal, goal), Eigen::Vector3d::Zero());
  EXPECT_EQ(c.Command(goal, goal), p.HoverInput());
}

TEST(LqrBackupControllerTest, StoresTheRiccatiSolution) {
  const LqrBackupController c = DefaultController();
  ASSERT_EQ(c.cost_to_go().rows(), 6);
  EXPECT_LE((c.cost_to_go() - c.cost_to_go().transpose()).norm(), 1e-12 * c.cost_to_go().norm());
  EXPECT_EQ(c.params().mass_kg, QuadrotorParams{}.mass_kg);
}

// --- @throws -------------------------------------------------------------------------------------

TEST(LqrBackupControllerTest, ThrowsOnWrongModelShape) {
  const QuadrotorParams p;
  DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, kDt);
  d.A_d = Eigen::MatrixXd::Identity(5, 5);
  EXPECT_THROW(LqrBackupController(d, p, LqrWeights::Default(p)), std::invalid_argument);
  d = dynamics::DiscretizeHoverModel(p, kDt);
  d.B_d = Eigen::MatrixXd::Zero(6, 2);
  EXPECT_THROW(LqrBackupController(d, p, LqrWeights::Default(p)), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsOnNonFiniteModel) {
  const QuadrotorParams p;
  DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, kDt);
  d.A_d(1, 4) = kNaN;
  EXPECT_THROW(LqrBackupController(d, p, LqrWeights::Default(p)), std::invalid_argument);
  d = dynamics::DiscretizeHoverModel(p, kDt);
  d.B_d(5, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(LqrBackupController(d, p, LqrWeights::Default(p)), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsOnInvalidParams) {
  QuadrotorParams bad;
  bad.max_tilt_rad = 0.0;
  const QuadrotorParams p;
  EXPECT_THROW(
      LqrBackupController(dynamics::DiscretizeHoverModel(p, kDt), bad, LqrWeights::Default(p)),
      std::invalid_argument);
  EXPECT_THROW(LqrWeights::Default(bad), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsOnInvalidWeights) {
  const QuadrotorParams p;
  const DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, kDt);
  LqrWeights w = LqrWeights::Default(p);
  w.q_diag(2) = -1.0;
  EXPECT_THROW(w.Validate(), std::invalid_argument);
  EXPECT_THROW(LqrBackupController(d, p, w), std::invalid_argument);
  w = LqrWeights::Default(p);
  w.q_diag(4) = kNaN;
  EXPECT_THROW(LqrBackupController(d, p, w), std::invalid_argument);
  w = LqrWeights::Default(p);
  w.r_diag(1) = 0.0;
  EXPECT_THROW(w.Validate(), std::invalid_argument);
  EXPECT_THROW(LqrBackupController(d, p, w), std::invalid_argument);
  w = LqrWeights::Default(p);
  w.r_diag(0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(LqrBackupController(d, p, w), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsWhenNoStabilizingGainExists) {
  const QuadrotorParams p;
  DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, kDt);
  d.B_d.setZero();  // the double integrators cannot be stabilized
  EXPECT_THROW(LqrBackupController(d, p, LqrWeights::Default(p)), std::invalid_argument);
}

TEST(LqrWeightsTest, BrysonThrowsOnNonPositiveOrNonFiniteMaxima) {
  const Eigen::Matrix<double, 6, 1> x_max = Eigen::Matrix<double, 6, 1>::Constant(0.1);
  const Eigen::Vector3d u_max = Eigen::Vector3d::Constant(0.2);
  EXPECT_NO_THROW(LqrWeights::Bryson(x_max, u_max));
  Eigen::Matrix<double, 6, 1> bad_x = x_max;
  bad_x(3) = 0.0;
  EXPECT_THROW(LqrWeights::Bryson(bad_x, u_max), std::invalid_argument);
  bad_x(3) = kNaN;
  EXPECT_THROW(LqrWeights::Bryson(bad_x, u_max), std::invalid_argument);
  Eigen::Vector3d bad_u = u_max;
  bad_u(1) = -0.2;
  EXPECT_THROW(LqrWeights::Bryson(x_max, bad_u), std::invalid_argument);
  bad_u(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(LqrWeights::Bryson(x_max, bad_u), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsOnNonFiniteStateOrGoal) {
  const LqrBackupController c = DefaultController();
  State bad = State::Zero();
  bad(2) = kNaN;
  const State ok = State::Zero();
  EXPECT_THROW(c.DeviationInput(bad, ok), std::invalid_argument);
  EXPECT_THROW(c.DeviationInput(ok, bad), std::invalid_argument);
  EXPECT_THROW(c.Command(bad, ok), std::invalid_argument);
  EXPECT_THROW(c.Command(ok, bad), std::invalid_argument);
  EXPECT_THROW(c.UnclippedDeviationInput(bad, ok), std::invalid_argument);
  EXPECT_THROW(c.UnclippedDeviationInput(ok, bad), std::invalid_argument);
}

TEST(LqrBackupControllerTest, ThrowsWhenTheErrorOverflows) {
  const LqrBackupController c = DefaultController();
  State x = State::Constant(1e308);
  State goal = State::Constant(-1e308);  // x − g = +inf
  EXPECT_THROW(c.DeviationInput(x, goal), std::invalid_argument);
  EXPECT_THROW(c.Command(x, goal), std::invalid_argument);
  EXPECT_THROW(c.UnclippedDeviationInput(x, goal), std::invalid_argument);
}


// The backup on the attitude-lag model (dynamics/prediction_model.h): a stabilizing gain over [p; v; θ; φ], the
// paper's gain in the limit of a fast lag, and states of the wrong size rejected.
TEST(LqrBackupControllerTest, OnTheAttitudeLagModelTheLoopIsStableAndTendsToThePapersGain) {
  const QuadrotorParams p;
  dynamics::PredictionModelConfig lag;
  lag.kind = dynamics::PlantModelKind::kAttitudeLag;
  lag.attitude_time_constant_s = 0.05;
  const dynamics::PredictionModel model(lag, p, kDt);
  const LqrBackupController c(model.discrete(), p, LqrWeights::Default(p));
  ASSERT_EQ(c.state_dim(), 8);
  const Eigen::MatrixXd closed = model.discrete().A_d - model.discrete().B_d * c.gain();
  const double radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_LT(radius, 1.0);
  // Stable also on a plant whose lag is slower than the model's (τ = 0.08 s against 0.05 s).
  lag.attitude_time_constant_s = 0.08;
  const dynamics::PredictionModel slower(lag, p, kDt);
  EXPECT_LT((slower.discrete().A_d - slower.discrete().B_d * c.gain()).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  // A fast lag: with no weight on the attitude states, the gain on [p; v] tends to the paper model's LQR, and the
  // gain on the attitude vanishes.
  lag.attitude_time_constant_s = 1e-4;
  const dynamics::PredictionModel fast(lag, p, kDt);
  const LqrBackupController c_fast(fast.discrete(), p, LqrWeights::Default(p));
  const Eigen::MatrixXd K6 = DefaultController(p).gain();
  EXPECT_LT((c_fast.gain().leftCols<6>() - K6).cwiseAbs().maxCoeff(), 1e-2 * K6.cwiseAbs().maxCoeff());
  EXPECT_LT(c_fast.gain().rightCols<2>().cwiseAbs().maxCoeff(), 1e-2);
  // With τ = 0.05 s the gain feeds back the attitude reached.
  EXPECT_GT(std::abs(c.gain()(dynamics::kPitchIndex, dynamics::kLagPitchStateIndex)), 0.1);
  // The 8-D controller wants 8-D states.
  const State x = State::Zero();
  EXPECT_THROW(c.Command(x, x), std::invalid_argument);
  EXPECT_NO_THROW(c.Command(model.StateOf(x, Eigen::Vector3d::Zero()), model.GoalOf(x)));
  // A pitch already reached needs less pitch command to hold still: the gain acts on θ.
  const Eigen::VectorXd pitched = model.StateOf(x, Eigen::Vector3d(0.0, 0.1, 0.0));
  EXPECT_LT(c.DeviationInput(pitched, model.GoalOf(x))(dynamics::kPitchIndex), 0.0);
}

}  // namespace
}  // namespace skyshield::control
