skyshield_add_library(estimation
  SOURCES linear_kalman_filter.cc axis_models.cc alpha_beta_filter.cc state_estimator.cc
  DEPS skyshield::dynamics skyshield::util Eigen3::Eigen)
