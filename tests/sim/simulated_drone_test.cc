#include "sim/simulated_drone.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "config/scenario_loader.h"
#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"

namespace skyshield::sim {
namespace {

const std::string kCanyon =
    std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon.textproto";

// Free space: no walls, no air, no ground effect, no sensor noise.
SimConfig CalmConfig() {
  SimConfig c;
  c.field.wall_mean_accel_mps2 = 0.0;
  c.field.calm_turbulence_std_mps2.setZero();
  c.field.wall_turbulence_std_mps2.setZero();
  c.field.ground_effect = false;
  c.drone.mocap_noise_std_m = 0.0;
  c.drone.attitude_noise_std_rad = 0.0;
  return c;
}

TEST(SimulatedDroneTest, FreeFallMatchesTheAnalyticSolution) {
  SimConfig c = CalmConfig();
  SimulatedDrone drone(c, Eigen::Vector3d(0.2, -0.1, 2.0), 1);
  for (int k = 0; k < 25; ++k) drone.Step(dynamics::Input(0.0, 0.0, 0.0));
  const double t = 0.5, g = c.quadrotor.gravity_mps2;
  EXPECT_NEAR(drone.truth().state(2), 2.0 - 0.5 * g * t * t, 1e-12);
  EXPECT_NEAR(drone.truth().state(5), -g * t, 1e-12);
  EXPECT_NEAR(drone.truth().state(0), 0.2, 1e-15);
  EXPECT_NEAR(drone.truth().time_s, t, 1e-15);
}

// Simpson's rule on [0, T] with n (even) intervals.
double Simpson(const std::function<double(double)>& f, double T, int n) {
  const double h = T / n;
  double s = f(0.0) + f(T);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return s * h / 3.0;
}

TEST(SimulatedDroneTest, ConstantTiltMatchesQuadratureOfTheAttitudeLagSolution) {
  // Commanded θ_c with f_T = m g / cos θ_c; the lag gives θ(t) = θ_c (1 − e^{−t/τ}), so
  //   v_x(T) = ∫₀ᵀ (f/m) sin θ(s) ds,  x(T) = ∫₀ᵀ (T − s)(f/m) sin θ(s) ds,
  //   z(T) − z₀ = ∫₀ᵀ (T − s) ((f/m) cos θ(s) − g) ds,
  // integrated here independently by Simpson's rule.
  SimConfig c = CalmConfig();
  const double theta_c = 0.2, tau = c.drone.attitude_time_constant_s;
  const double m = c.quadrotor.mass_kg, g = c.quadrotor.gravity_mps2;
  const double f = m * g / std::cos(theta_c);
  SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  for (int k = 0; k < 50; ++k) drone.Step(dynamics::Input(f, 0.0, theta_c));
  const double T = 1.0;
  const auto theta = [&](double s) { return theta_c * (1.0 - std::exp(-s / tau)); };
  const double vx = Simpson([&](double s) { return f / m * std::sin(theta(s)); }, T, 20000);
  const double x =
      Simpson([&](double s) { return (T - s) * f / m * std::sin(theta(s)); }, T, 20000);
  const double dz =
      Simpson([&](double s) { return (T - s) * (f / m * std::cos(theta(s)) - g); }, T, 20000);
  EXPECT_NEAR(drone.truth().state(3), vx, 1e-9);
  EXPECT_NEAR(drone.truth().state(0), x, 1e-9);
  EXPECT_NEAR(drone.truth().state(2), 1.0 + dz, 1e-9);
  EXPECT_NEAR(drone.truth().attitude_rad(1), theta(T), 1e-9);
  // After 20 τ the acceleration is the constant-tilt one, (f/m) sin θ_c = g tan θ_c.
  EXPECT_NEAR(vx / T, g * std::tan(theta_c), 0.06 * g * std::tan(theta_c));
}

// True state after 1 s of a varying command, with the lag sharpened to τ = 10 ms so that the
// integration error is well above round-off.
dynamics::State FlyWithSubsteps(int substeps) {
  SimConfig c = CalmConfig();
  c.drone.attitude_time_constant_s = 0.01;
  c.drone.substeps_per_period = substeps;
  c.drone.mocap_period_substeps = substeps;
  SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.02 * k;
    drone.Step(dynamics::Input(0.33 + 0.05 * std::sin(7.0 * t), 0.3 * std::cos(5.0 * t),
                               0.3 * std::sin(3.0 * t)));
  }
  return drone.truth().state;
}

TEST(SimulatedDroneTest, IntegrationConvergesWithOrderFour) {
  const dynamics::State reference = FlyWithSubsteps(1280);
  const double e10 = (FlyWithSubsteps(10) - reference).norm();
  const double e20 = (FlyWithSubsteps(20) - reference).norm();
  const double e40 = (FlyWithSubsteps(40) - reference).norm();
  EXPECT_GT(e10, 1e-9);  // measurable
  EXPECT_NEAR(std::log2(e10 / e20), 4.0, 0.3);
  EXPECT_NEAR(std::log2(e20 / e40), 4.0, 0.3);
}

TEST(SimulatedDroneTest, HoverIsAnEquilibriumInCalmAir) {
  SimConfig c = CalmConfig();
  SimulatedDrone drone(c, Eigen::Vector3d(0.1, 0.2, 0.5), 1);
  for (int k = 0; k < 100; ++k) drone.Step(c.quadrotor.HoverInput());
  EXPECT_LT((drone.truth().state.head<3>() - Eigen::Vector3d(0.1, 0.2, 0.5)).norm(), 1e-12);
  EXPECT_LT(drone.truth().state.tail<3>().norm(), 1e-12);
  EXPECT_LT(drone.measurement().state.tail<3>().norm(), 1e-12);
  EXPECT_LT(drone.truth().model_disturbance.norm(), 1e-12);
}

TEST(SimulatedDroneTest, ModelDisturbanceIsTheLinearModelsResidual) {
  const config::Scenario s = config::LoadScenarioFile(kCanyon);
  SimulatedDrone drone(s.sim, Eigen::Vector3d(0.0, 1.3, 0.5), 3);
  const dynamics::DiscreteLinearModel model = dynamics::DiscretizeHoverModel(s.quadrotor, 0.02);
  const dynamics::Input u(0.32, 0.05, -0.04);
  for (int k = 0; k < 20; ++k) {
    const dynamics::State before = drone.truth().state;
    drone.Step(u);
    const dynamics::State expected =
        drone.truth().state - (model.A_d * before + model.B_d * (u - s.quadrotor.HoverInput()));
    EXPECT_LT((drone.truth().model_disturbance - expected).norm(), 1e-12);
  }
  // Attitude lag, nonlinearity and air together: clearly non-zero here.
  EXPECT_GT(drone.truth().model_disturbance.tail<3>().norm(), 1e-3);
}

TEST(SimulatedDroneTest, DeterministicPerSeed) {
  const config::Scenario s = config::LoadScenarioFile(kCanyon);
  const Eigen::Vector3d start(0.0, 1.45, 0.5);
  SimulatedDrone a(s.sim, start, 21), b(s.sim, start, 21), c(s.sim, start, 22);
  for (int k = 0; k < 100; ++k) {
    const dynamics::Input u = s.quadrotor.HoverInput();
    const Measurement ma = a.Step(u), mb = b.Step(u), mc = c.Step(u);
    EXPECT_EQ(ma.state, mb.state);
    EXPECT_EQ(a.truth().state, b.truth().state);
    EXPECT_EQ(a.truth().disturbance_accel_mps2, b.truth().disturbance_accel_mps2);
    EXPECT_NE(ma.state, mc.state);
  }
}

TEST(SimulatedDroneTest, MotionCaptureNoiseHasTheConfiguredStandardDeviation) {
  SimConfig c = CalmConfig();
  c.drone.mocap_noise_std_m = 3e-4;
  c.estimator.position_noise_std_m = 3e-4;
  for (const estimation::EstimatorKind kind : {estimation::EstimatorKind::kKalman, estimation::EstimatorKind::kAlphaBeta}) {
    SCOPED_TRACE(estimation::EstimatorKindName(kind));
    c.estimator.kind = kind;
    SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 0.5), 4);
    double sample2 = 0.0, estimate2 = 0.0, velocity2 = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const Measurement m = drone.Step(c.quadrotor.HoverInput());
      sample2 += (m.mocap_position_m - drone.truth().state.head<3>()).squaredNorm();
      estimate2 += (m.state.head<3>() - drone.truth().state.head<3>()).squaredNorm();
      velocity2 += m.state.tail<3>().squaredNorm();
    }
    EXPECT_NEAR(std::sqrt(sample2 / (3 * n)), 3e-4, 3e-4 * 0.02);
    if (kind == estimation::EstimatorKind::kKalman) {
      // The filter's position is better than one sample, and as good as its covariance says (±20 %).
      const double rms = std::sqrt(estimate2 / (3 * n));
      EXPECT_LT(rms, 0.7 * 3e-4);
      const Eigen::Vector3d predicted = drone.measurement().position_std_m;
      EXPECT_NEAR(rms, predicted.norm() / std::sqrt(3.0), 0.2 * rms);
    } else {
      EXPECT_EQ(estimate2, sample2);  // the α-β estimate's position is the raw sample
    }
    // The velocity at hover: a few mm/s of noise.
    EXPECT_LT(std::sqrt(velocity2 / (3 * n)), 0.006);
  }
}

TEST(SimulatedDroneTest, SaturatesTheCommandIntoU) {
  SimConfig c = CalmConfig();
  SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  drone.Step(dynamics::Input(10.0, -1.0, 2.0));
  EXPECT_EQ(drone.truth().applied_input, dynamics::Input(c.quadrotor.thrust_max_n, -0.35, 0.35));
  drone.Step(dynamics::Input(-1.0, 0.1, 0.0));
  EXPECT_EQ(drone.truth().applied_input(0), c.quadrotor.thrust_min_n);
}

TEST(SimulatedDroneTest, NonFiniteCommandThrowsAndDoesNotAdvance) {
  SimulatedDrone drone(CalmConfig(), Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  EXPECT_THROW(drone.Step(dynamics::Input(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_EQ(drone.step_count(), 0);
  EXPECT_EQ(drone.truth().time_s, 0.0);
}

TEST(SimulatedDroneTest, ThrowsOnABadStart) {
  const config::Scenario s = config::LoadScenarioFile(kCanyon);
  EXPECT_THROW(SimulatedDrone(s.sim, Eigen::Vector3d(0.0, 0.0, 0.01), 1),
               std::invalid_argument);  // below rest
  EXPECT_THROW(SimulatedDrone(s.sim, Eigen::Vector3d(0.1, 1.5, 0.5), 1),
               std::invalid_argument);  // in a wall
  EXPECT_THROW(SimulatedDrone(s.sim, Eigen::Vector3d(0.0, std::nan(""), 0.5), 1),
               std::invalid_argument);
  SimConfig slow = CalmConfig();
  slow.drone.substeps_per_period = 5;  // 250 Hz
  slow.drone.mocap_period_substeps = 1;
  EXPECT_THROW(SimulatedDrone(slow, Eigen::Vector3d(0, 0, 1), 1), std::invalid_argument);
}

TEST(SimulatedDroneTest, WallCollisionIsDetectedReportedAndFreezesTheDrone) {
  const config::Scenario s = config::LoadScenarioFile(kCanyon);
  SimulatedDrone drone(s.sim, Eigen::Vector3d(0.0, 1.5, 0.5), 1);
  const double f = s.quadrotor.HoverThrustN() / std::cos(0.3);
  int steps = 0;
  while (!drone.truth().collided && steps < 200) {
    drone.Step(dynamics::Input(f, 0.0, 0.3));  // pitch: accelerate towards +x
    ++steps;
  }
  ASSERT_TRUE(drone.truth().collided);
  EXPECT_EQ(drone.truth().collision, CollisionKind::kWall);
  EXPECT_EQ(s.sim.world.walls()[drone.truth().collision_wall].name, "right_narrow");
  EXPECT_LE(drone.truth().wall_clearance_m, 0.0);
  EXPECT_LE(drone.truth().min_wall_clearance_m, 0.0);
  // At most one substep of travel into the wall (about 1 mm at these speeds).
  EXPECT_GT(drone.truth().wall_clearance_m, -2e-3);
  const dynamics::State frozen = drone.truth().state;
  drone.Step(dynamics::Input(f, 0.0, 0.3));
  EXPECT_EQ(drone.truth().state, frozen);
  EXPECT_TRUE(drone.truth().collided);
}

TEST(SimulatedDroneTest, HardFloorContactIsACrashAGentleOneIsNot) {
  SimConfig c = CalmConfig();
  SimulatedDrone dropped(c, Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  for (int k = 0; k < 40 && !dropped.truth().collided; ++k) dropped.Step(dynamics::Input::Zero());
  EXPECT_TRUE(dropped.truth().collided);
  EXPECT_EQ(dropped.truth().collision, CollisionKind::kFloor);

  // Resting on the floor with less than hover thrust: held, not crashed.
  const double rest_z = c.drone.footprint_half_extents_m.z();
  SimulatedDrone resting(c, Eigen::Vector3d(0.0, 0.0, rest_z), 1);
  EXPECT_TRUE(resting.truth().on_ground);
  for (int k = 0; k < 50; ++k) resting.Step(dynamics::Input(0.2, 0.1, 0.1));
  EXPECT_FALSE(resting.truth().collided);
  EXPECT_TRUE(resting.truth().on_ground);
  EXPECT_TRUE(resting.truth().ground_contact_in_step);
  EXPECT_NEAR(resting.truth().state(2), rest_z, 1e-15);
  EXPECT_EQ(resting.truth().state.tail<3>(), Eigen::Vector3d::Zero());

  // Descending at 0.3 m/s onto the floor (below the 0.5 m/s limit): a touchdown.
  SimulatedDrone landing(c, Eigen::Vector3d(0.0, 0.0, rest_z + 0.05), 1);
  const double m = c.quadrotor.mass_kg, g = c.quadrotor.gravity_mps2;
  for (int k = 0; k < 4; ++k)
    landing.Step(dynamics::Input(m * (g - 3.75), 0.0, 0.0));  // to −0.3 m/s
  for (int k = 0; k < 50; ++k) landing.Step(c.quadrotor.HoverInput());
  EXPECT_FALSE(landing.truth().collided);
  EXPECT_TRUE(landing.truth().on_ground);
}

TEST(SimulatedDroneTest, GroundEffectPushesUpNearTheFloor) {
  SimConfig c = CalmConfig();
  c.field.ground_effect = true;
  SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 0.1), 1);
  drone.Step(c.quadrotor.HoverInput());
  const double R = c.field.rotor_radius_m;
  const double expected =
      c.quadrotor.gravity_mps2 * (1.0 / (1.0 - std::pow(R / (4.0 * 0.1), 2)) - 1.0);
  EXPECT_NEAR(drone.truth().disturbance_accel_mps2(2), expected, 1e-3 * expected);
  EXPECT_GT(drone.truth().state(5), 0.0);
}


// The attitude-lag prediction model (dynamics/prediction_model.h) with the simulator's τ explains the horizontal
// response to tilt steps that the paper's model misses: on the true states in calm air, its per-step velocity
// residual is a small fraction of the paper model's (what is left is the small-angle nonlinearity).
TEST(SimulatedDroneTest, TheAttitudeLagModelExplainsTheTiltResponse) {
  SimConfig c = CalmConfig();
  dynamics::PredictionModelConfig lag;
  lag.kind = dynamics::PlantModelKind::kAttitudeLag;
  lag.attitude_time_constant_s = c.drone.attitude_time_constant_s;
  const dynamics::PredictionModel model(lag, c.quadrotor, c.control_period_s);
  SimulatedDrone drone(c, Eigen::Vector3d(0.0, 0.0, 1.0), 1);
  const auto model_state = [&](const Truth& t) {
    return model.StateOfRollPitch(t.state, t.attitude_rad);
  };
  double paper_max = 0.0, lag_max = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double tilt = (k / 5) % 2 == 0 ? 0.05 : -0.05;
    const dynamics::Input u(c.quadrotor.HoverThrustN(), -0.6 * tilt, tilt);
    const Eigen::VectorXd before = model_state(drone.truth());
    drone.Step(u);
    const Eigen::VectorXd w = model.Disturbance(before, u - c.quadrotor.HoverInput(), model_state(drone.truth()));
    paper_max = std::max(paper_max, drone.truth().model_disturbance.segment<2>(3).cwiseAbs().maxCoeff());
    lag_max = std::max(lag_max, w.segment<2>(3).cwiseAbs().maxCoeff());
    EXPECT_LT(w.tail<2>().cwiseAbs().maxCoeff(), 1e-8);  // the sim's attitude is the lag (RK4 substeps)
  }
  EXPECT_GT(paper_max, 5e-3);
  EXPECT_LT(lag_max, 0.02 * paper_max);
}

}  // namespace
}  // namespace skyshield::sim
