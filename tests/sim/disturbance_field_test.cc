#include "sim/disturbance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "config/scenario_loader.h"

namespace skyshield::sim {
namespace {

const std::string kCanyon =
    std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon.textproto";

config::Scenario Canyon() { return config::LoadScenarioFile(kCanyon); }

const Eigen::Vector3d kNarrowCentre(0.0, 1.5, 0.5);
const Eigen::Vector3d kOpenCentre(0.0, 0.5, 0.5);

TEST(DisturbanceFieldTest, ConfinementAndIntensityMatchTheFormula) {
  const config::Scenario s = Canyon();
  const DisturbanceField field(s.sim.field, s.sim.world, 1);
  const DisturbanceFieldConfig& c = s.sim.field;
  // Narrow part: both walls 0.12 m from the centre line.
  const double c_narrow = 2.0 * std::exp(-0.12 / c.wall_decay_length_m);
  // Open space at y = 0.5: the nearest point of each wall is its entrance corner (±0.45, 1.0).
  const double c_open = 2.0 * std::exp(-std::hypot(0.45, 0.5) / c.wall_decay_length_m);
  const FieldSample narrow = field.Sample(kNarrowCentre);
  const FieldSample open = field.Sample(kOpenCentre);
  EXPECT_NEAR(narrow.confinement, c_narrow, 1e-12);
  EXPECT_NEAR(open.confinement, c_open, 1e-12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(narrow.turbulence_std_mps2(i),
                c.calm_turbulence_std_mps2(i) + c_narrow * c.wall_turbulence_std_mps2(i), 1e-12);
    EXPECT_NEAR(open.turbulence_std_mps2(i),
                c.calm_turbulence_std_mps2(i) + c_open * c.wall_turbulence_std_mps2(i), 1e-12);
  }
}

TEST(DisturbanceFieldTest, NarrowPartIsAtLeastThreeAndAHalfTimesRougherHorizontally) {
  // The stated factor (README "Simulated world"): σ(narrow)/σ(open) = 3.8 in x and y, 2.1 in z.
  const config::Scenario s = Canyon();
  const DisturbanceField field(s.sim.field, s.sim.world, 1);
  const FieldSample narrow = field.Sample(kNarrowCentre);
  const FieldSample open = field.Sample(kOpenCentre);
  const Eigen::Vector3d ratio = narrow.turbulence_std_mps2.cwiseQuotient(open.turbulence_std_mps2);
  EXPECT_GT(ratio(0), 3.5);
  EXPECT_GT(ratio(1), 3.5);
  EXPECT_GT(ratio(2), 2.0);
  EXPECT_NEAR(ratio(0), 3.84, 0.01);
}

TEST(DisturbanceFieldTest, SampledAccelerationHasTheStatedStandardDeviation) {
  const config::Scenario s = Canyon();
  DisturbanceField field(s.sim.field, s.sim.world, 5);
  const double h = 0.02;
  const int n = 200000;  // 4000 s: 20000 correlation times
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d a = field.AccelerationMps2(kNarrowCentre);
    sum += a;
    sum2 += a.cwiseAbs2();
    field.AdvanceTurbulence(h);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d std = (sum2 / n - mean.cwiseAbs2()).cwiseSqrt();
  const FieldSample narrow = field.Sample(kNarrowCentre);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std(i) / narrow.turbulence_std_mps2(i), 1.0, 0.03) << i;
    EXPECT_NEAR(mean(i), narrow.mean_accel_mps2(i), 0.02 * narrow.turbulence_std_mps2(i) * 5) << i;
  }
}

TEST(DisturbanceFieldTest, TurbulenceIsOrnsteinUhlenbeckWithTheCorrelationTime) {
  const config::Scenario s = Canyon();
  DisturbanceField field(s.sim.field, s.sim.world, 9);
  const double tau = s.sim.field.turbulence_correlation_time_s;
  const double h = 0.01;
  const int lag = static_cast<int>(std::round(tau / h));
  const int n = 400000;
  std::vector<double> eta(n);
  for (int k = 0; k < n; ++k) {
    eta[k] = field.turbulence_state()(0);
    field.AdvanceTurbulence(h);
  }
  double var = 0.0, cov = 0.0;
  for (int k = 0; k + lag < n; ++k) {
    var += eta[k] * eta[k];
    cov += eta[k] * eta[k + lag];
  }
  EXPECT_NEAR(var / (n - lag), 1.0, 0.04);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.03);
}

TEST(DisturbanceFieldTest, DeterministicPerSeed) {
  const config::Scenario s = Canyon();
  DisturbanceField a(s.sim.field, s.sim.world, 77), b(s.sim.field, s.sim.world, 77);
  DisturbanceField c(s.sim.field, s.sim.world, 78);
  int differ = 0;
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(a.AccelerationMps2(kNarrowCentre), b.AccelerationMps2(kNarrowCentre));
    if (a.AccelerationMps2(kNarrowCentre) != c.AccelerationMps2(kNarrowCentre)) ++differ;
    a.AdvanceTurbulence(0.002);
    b.AdvanceTurbulence(0.002);
    c.AdvanceTurbulence(0.002);
  }
  EXPECT_EQ(differ, 500);
}

TEST(DisturbanceFieldTest, MeanPushIsAwayFromTheWalls) {
  const config::Scenario s = Canyon();
  const DisturbanceField field(s.sim.field, s.sim.world, 1);
  // Symmetric canyon: no sideways push on the centre line.
  EXPECT_NEAR(field.Sample(kNarrowCentre).mean_accel_mps2(0), 0.0, 1e-12);
  // Off the centre line, back towards it.
  EXPECT_LT(field.Sample(Eigen::Vector3d(0.03, 1.5, 0.5)).mean_accel_mps2(0), -0.05);
  EXPECT_GT(field.Sample(Eigen::Vector3d(-0.03, 1.5, 0.5)).mean_accel_mps2(0), 0.05);
  // The converging walls push back towards the entrance, more as they close in.
  const double ay_12 = field.Sample(Eigen::Vector3d(0.0, 1.2, 0.5)).mean_accel_mps2(1);
  const double ay_13 = field.Sample(Eigen::Vector3d(0.0, 1.3, 0.5)).mean_accel_mps2(1);
  EXPECT_LT(ay_12, 0.0);
  EXPECT_LT(ay_13, ay_12);
  // Calm far away.
  EXPECT_LT(field.Sample(Eigen::Vector3d(0.0, -1.0, 0.5)).mean_accel_mps2.norm(), 1e-4);
}

TEST(DisturbanceFieldTest, GroundEffectFollowsCheesemanAndBennett) {
  DisturbanceFieldConfig c;
  c.rotor_radius_m = 0.02;
  const DisturbanceField field(c, World(0.0, {}), 1);
  EXPECT_NEAR(field.GroundEffectThrustFactor(0.1), 1.0 / (1.0 - std::pow(0.02 / 0.4, 2)), 1e-15);
  EXPECT_NEAR(field.GroundEffectThrustFactor(0.01), 16.0 / 15.0, 1e-15);  // clamped at h = R
  EXPECT_NEAR(field.GroundEffectThrustFactor(0.5) - 1.0, 1e-4, 1e-7);  // (R/4h)² = 1e-4 at 0.5 m
  EXPECT_THROW(field.GroundEffectThrustFactor(std::nan("")), std::invalid_argument);
  c.ground_effect = false;
  EXPECT_EQ(DisturbanceField(c, World(0.0, {}), 1).GroundEffectThrustFactor(0.03), 1.0);
}

TEST(DisturbanceFieldTest, ThrowsOnInvalidConfigOrInput) {
  const auto throws = [](auto mutate) {
    DisturbanceFieldConfig c;
    mutate(c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
    EXPECT_THROW(DisturbanceField(c, World(0.0, {}), 1), std::invalid_argument);
  };
  throws([](DisturbanceFieldConfig& c) { c.wall_decay_length_m = 0.0; });
  throws([](DisturbanceFieldConfig& c) { c.wall_mean_accel_mps2 = std::nan(""); });
  throws([](DisturbanceFieldConfig& c) { c.calm_turbulence_std_mps2(1) = -0.1; });
  throws([](DisturbanceFieldConfig& c) {
    c.wall_turbulence_std_mps2(2) = std::numeric_limits<double>::infinity();
  });
  throws([](DisturbanceFieldConfig& c) { c.turbulence_correlation_time_s = -1.0; });
  throws([](DisturbanceFieldConfig& c) { c.rotor_radius_m = 0.0; });
  DisturbanceField field(DisturbanceFieldConfig{}, World(0.0, {}), 1);
  EXPECT_THROW(field.Sample(Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_THROW(field.AdvanceTurbulence(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::sim
