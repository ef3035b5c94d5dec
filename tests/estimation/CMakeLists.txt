skyshield_add_test(estimation_test
  SOURCES linear_kalman_filter_test.cc
  DEPS skyshield::estimation skyshield::sim)
