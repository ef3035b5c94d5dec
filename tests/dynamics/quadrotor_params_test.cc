#include "dynamics/quadrotor_params.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace skyshield::dynamics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(QuadrotorParamsTest, DefaultsAreValidAndDescribeACrazyflie) {
  const QuadrotorParams p;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.032);
  EXPECT_DOUBLE_EQ(p.HoverThrustN(), 0.032 * 9.81);
  EXPECT_EQ(p.HoverInput(), Input(0.032 * 9.81, 0.0, 0.0));
}

TEST(QuadrotorParamsTest, InputBoxAndDeviationBox) {
  QuadrotorParams p;
  p.thrust_min_n = 0.05;
  p.thrust_max_n = 0.5;
  p.max_tilt_rad = 0.3;
  EXPECT_EQ(p.InputLower(), Input(0.05, -0.3, -0.3));
  EXPECT_EQ(p.InputUpper(), Input(0.5, 0.3, 0.3));
  const double hover = p.HoverThrustN();
  EXPECT_DOUBLE_EQ(p.DeviationInputLower()(0), 0.05 - hover);
  EXPECT_DOUBLE_EQ(p.DeviationInputUpper()(0), 0.5 - hover);
  EXPECT_DOUBLE_EQ(p.DeviationInputLower()(1), -0.3);
  EXPECT_DOUBLE_EQ(p.DeviationInputUpper()(2), 0.3);
  // U − u_hover contains 0 strictly.
  EXPECT_TRUE((p.DeviationInputLower().array() < 0.0).all());
  EXPECT_TRUE((p.DeviationInputUpper().array() > 0.0).all());
}

QuadrotorParams With(double QuadrotorParams::*field, double value) {
  QuadrotorParams p;
  p.*field = value;
  return p;
}

TEST(QuadrotorParamsTest, ThrowsOnNonFiniteField) {
  for (double QuadrotorParams::*field :
       {&QuadrotorParams::mass_kg, &QuadrotorParams::gravity_mps2, &QuadrotorParams::thrust_min_n,
        &QuadrotorParams::thrust_max_n, &QuadrotorParams::max_tilt_rad}) {
    EXPECT_THROW(With(field, kNaN).Validate(), std::invalid_argument);
    EXPECT_THROW(With(field, kInf).Validate(), std::invalid_argument);
  }
}

TEST(QuadrotorParamsTest, ThrowsOnNonPositiveMass) {
  EXPECT_THROW(With(&QuadrotorParams::mass_kg, 0.0).Validate(), std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::mass_kg, -0.032).Validate(), std::invalid_argument);
}

TEST(QuadrotorParamsTest, ThrowsOnNonPositiveGravity) {
  EXPECT_THROW(With(&QuadrotorParams::gravity_mps2, 0.0).Validate(), std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::gravity_mps2, -9.81).Validate(), std::invalid_argument);
}

TEST(QuadrotorParamsTest, ThrowsOnNegativeThrustMin) {
  EXPECT_THROW(With(&QuadrotorParams::thrust_min_n, -1e-6).Validate(), std::invalid_argument);
}

TEST(QuadrotorParamsTest, ThrowsWhenThrustMaxCannotHover) {
  const double hover = QuadrotorParams{}.HoverThrustN();
  EXPECT_THROW(With(&QuadrotorParams::thrust_max_n, hover).Validate(), std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::thrust_max_n, 0.1).Validate(), std::invalid_argument);
  EXPECT_NO_THROW(With(&QuadrotorParams::thrust_max_n, hover * 1.01).Validate());
  // A heavier drone with the default thrust cannot hover either.
  EXPECT_THROW(With(&QuadrotorParams::mass_kg, 0.06).Validate(), std::invalid_argument);
}

TEST(QuadrotorParamsTest, ThrowsWhenThrustMinReachesHover) {
  const double hover = QuadrotorParams{}.HoverThrustN();
  EXPECT_THROW(With(&QuadrotorParams::thrust_min_n, hover).Validate(), std::invalid_argument);
  EXPECT_NO_THROW(With(&QuadrotorParams::thrust_min_n, hover * 0.99).Validate());
}

TEST(QuadrotorParamsTest, ThrowsOnTiltOutsideOpenQuarterTurn) {
  EXPECT_THROW(With(&QuadrotorParams::max_tilt_rad, 0.0).Validate(), std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::max_tilt_rad, -0.1).Validate(), std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::max_tilt_rad, 1.5707963267948966).Validate(),
               std::invalid_argument);
  EXPECT_THROW(With(&QuadrotorParams::max_tilt_rad, 2.0).Validate(), std::invalid_argument);
  EXPECT_NO_THROW(With(&QuadrotorParams::max_tilt_rad, 1.5).Validate());
}

}  // namespace
}  // namespace skyshield::dynamics
