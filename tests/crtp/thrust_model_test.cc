#include "crtp/thrust_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skyshield::crtp {
namespace {

// 4 × (2.130295e-11 pwm² + 1.032633e-6 pwm + 5.484560e-4), evaluated by hand.
TEST(ThrustModel, AnalyticValues) {
  const ThrustModel model;
  EXPECT_EQ(model.ThrustNewtonsFromCommand(0), 0.0);  // motors off, not 4c
  // pwm 10000: 2.130295e-3 + 1.032633e-2 + 5.484560e-4 = 0.013005081 per motor.
  EXPECT_NEAR(model.ThrustNewtonsFromCommand(10000), 4 * 0.013005081, 1e-12);
  // pwm 60000: 0.0766906 + 0.06195798 + 5.48456e-4 = 0.139197056 per motor (dynamics' clamp thrust).
  EXPECT_NEAR(model.ThrustNewtonsFromCommand(60000), 0.556788224, 1e-9);
  EXPECT_NEAR(model.MaxThrustNewtons(), 0.556788224, 1e-9);
  // Above the firmware's MAX_THRUST the motors see 60000.
  EXPECT_EQ(model.ThrustNewtonsFromCommand(65535), model.ThrustNewtonsFromCommand(60000));
}

TEST(ThrustModel, HoverCommandOfA32GramDrone) {
  const ThrustModel model;
  // m g / 4 = 0.032 × 9.81 / 4 = 0.07848 N per motor; positive root of the quadratic.
  const double a = 2.130295e-11, b = 1.032633e-6, c = 5.484560e-4;
  const double pwm = (-b + std::sqrt(b * b + 4 * a * (0.07848 - c))) / (2 * a);
  EXPECT_EQ(model.CommandFromThrustNewtons(0.032 * 9.81), static_cast<uint16_t>(std::lround(pwm)));
}

TEST(ThrustModel, RoundTripWithinOneCommandStep) {
  const ThrustModel model;
  for (int command = 1; command <= 60000; command += 7) {
    const double thrust_n = model.ThrustNewtonsFromCommand(static_cast<uint16_t>(command));
    EXPECT_EQ(model.CommandFromThrustNewtons(thrust_n), command) << command;
  }
  // Between two commands the inverse lands on one of them.
  for (double thrust_n = 0.003; thrust_n < 0.55; thrust_n += 0.0137) {
    const uint16_t command = model.CommandFromThrustNewtons(thrust_n);
    const double below = model.ThrustNewtonsFromCommand(static_cast<uint16_t>(command - 1));
    const double above = model.ThrustNewtonsFromCommand(static_cast<uint16_t>(command + 1));
    EXPECT_LE(below, thrust_n);
    EXPECT_GE(above, thrust_n);
  }
}

TEST(ThrustModel, Monotonic) {
  const ThrustModel model;
  double previous_n = model.ThrustNewtonsFromCommand(0);
  for (int command = 1; command <= 60000; ++command) {
    const double thrust_n = model.ThrustNewtonsFromCommand(static_cast<uint16_t>(command));
    ASSERT_GT(thrust_n, previous_n) << command;
    previous_n = thrust_n;
  }
  uint16_t previous_command = 0;
  for (double thrust_n = 0.0; thrust_n < 0.6; thrust_n += 1e-4) {
    const uint16_t command = model.CommandFromThrustNewtons(thrust_n);
    ASSERT_GE(command, previous_command) << thrust_n;
    previous_command = command;
  }
}

TEST(ThrustModel, Clamps) {
  const ThrustModel model;
  EXPECT_EQ(model.CommandFromThrustNewtons(0.0), 0);
  EXPECT_EQ(model.CommandFromThrustNewtons(-1.0), 0);
  EXPECT_EQ(model.CommandFromThrustNewtons(10.0), 60000);
  EXPECT_EQ(model.CommandFromThrustNewtons(model.MaxThrustNewtons()), 60000);
  // Positive but below 4 F(0) (what running motors give at least): the smallest non-zero command.
  EXPECT_EQ(model.CommandFromThrustNewtons(1e-6), 1);
  EXPECT_EQ(model.CommandFromThrustNewtons(4 * 5.484560e-4), 1);
}

TEST(ThrustModel, Configurable) {
  ThrustModelConfig config;
  config.a = 0.0;
  config.b = 1e-5;
  config.c = 0.0;
  config.motor_count = 2;
  const ThrustModel model(config);
  EXPECT_DOUBLE_EQ(model.ThrustNewtonsFromCommand(1000), 2 * 1e-2);
  EXPECT_EQ(model.CommandFromThrustNewtons(2 * 1e-2), 1000);
}

TEST(ThrustModel, Throws) {
  const ThrustModel model;
  EXPECT_THROW(model.CommandFromThrustNewtons(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(model.CommandFromThrustNewtons(std::numeric_limits<double>::infinity()), std::invalid_argument);
  ThrustModelConfig bad;
  bad.a = -1.0;
  EXPECT_THROW(ThrustModel{bad}, std::invalid_argument);
  bad = ThrustModelConfig{};
  bad.b = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ThrustModel{bad}, std::invalid_argument);
  bad = ThrustModelConfig{};
  bad.a = 0.0;
  bad.b = 0.0;
  EXPECT_THROW(ThrustModel{bad}, std::invalid_argument);
  bad = ThrustModelConfig{};
  bad.motor_count = 0;
  EXPECT_THROW(ThrustModel{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::crtp
