skyshield_add_test(estimation_test
  SOURCES linear_kalman_filter_test.cc alpha_beta_filter_test.cc state_estimator_test.cc
  DEPS skyshield::estimation skyshield::sim)

# Analysis tool (not a test): the attitude-lag Kalman filter against the simulator's α-β tracker on a
# `skyshield fly --trace` CSV. Run
#   build/tests/estimation/estimator_trace_check TRACE.csv [tau_s] [mocap_std_m]
add_executable(estimator_trace_check estimator_trace_check_main.cc)
target_link_libraries(estimator_trace_check PRIVATE skyshield::estimation)
