skyshield_add_test(dynamics_test
  SOURCES
    crazyflie_thrust_model_test.cc
    quadrotor_params_test.cc
    nonlinear_model_test.cc
    linear_model_test.cc
    attitude_lag_identification_test.cc
    prediction_model_test.cc
  DEPS skyshield::dynamics)
