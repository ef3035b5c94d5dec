skyshield_add_library(dynamics
  SOURCES
    crazyflie_thrust_model.cc
    quadrotor_params.cc
    nonlinear_model.cc
    linear_model.cc
    attitude_lag_identification.cc
    prediction_model.cc
  DEPS Eigen3::Eigen skyshield::util)
