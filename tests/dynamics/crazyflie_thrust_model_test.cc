#include "dynamics/crazyflie_thrust_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "dynamics/quadrotor_params.h"

namespace skyshield::dynamics {
namespace {

TEST(CrazyflieThrustModelTest, MatchesFoersterPolynomialAtKnownCommands) {
  // Values of 2.130295e-11 pwm² + 1.032633e-6 pwm + 5.484560e-4 evaluated by hand.
  EXPECT_NEAR(CrazyflieMotorThrustN(0.0), 5.484560e-4, 1e-15);
  EXPECT_NEAR(CrazyflieMotorThrustN(60000.0), 0.139197056, 1e-9);
  EXPECT_NEAR(CrazyflieMotorThrustN(65535.0), 0.15971474101, 1e-9);
}

TEST(CrazyflieThrustModelTest, DefaultThrustMaxIsFourMotorsAtTheSetpointClamp) {
  EXPECT_NEAR(kCrazyflieMotorCount * CrazyflieMotorThrustN(kCrazyflieThrustCommandClamp),
              kCrazyflieCollectiveThrustMaxN, 1e-12);
  EXPECT_EQ(QuadrotorParams{}.thrust_max_n, kCrazyflieCollectiveThrustMaxN);
  // The default drone can hover with margin (thrust-to-weight ≈ 1.77).
  EXPECT_GT(kCrazyflieCollectiveThrustMaxN / QuadrotorParams{}.HoverThrustN(), 1.7);
}

TEST(CrazyflieThrustModelTest, CommandForThrustInvertsTheModel) {
  for (double pwm = 0.0; pwm <= 65535.0; pwm += 1310.7) {
    EXPECT_NEAR(CrazyflieMotorCommandForThrust(CrazyflieMotorThrustN(pwm)), pwm, 1e-6) << pwm;
  }
  EXPECT_NEAR(CrazyflieMotorCommandForThrust(CrazyflieMotorThrustN(65535.0)), 65535.0, 1e-6);
}

TEST(CrazyflieThrustModelTest, ThrowsOnCommandOutsideRange) {
  EXPECT_THROW(CrazyflieMotorThrustN(-1.0), std::invalid_argument);
  EXPECT_THROW(CrazyflieMotorThrustN(65536.0), std::invalid_argument);
  EXPECT_THROW(CrazyflieMotorThrustN(std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

TEST(CrazyflieThrustModelTest, ThrowsOnThrustOutsideRange) {
  EXPECT_THROW(CrazyflieMotorCommandForThrust(0.0), std::invalid_argument);
  EXPECT_THROW(CrazyflieMotorCommandForThrust(0.2), std::invalid_argument);
  EXPECT_THROW(CrazyflieMotorCommandForThrust(std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::dynamics
