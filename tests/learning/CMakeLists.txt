skyshield_add_test(learning_test
  SOURCES
    sgd_regressor_test.cc
    sgd_golden_test.cc
    online_standard_scaler_test.cc
    experience_log_test.cc
    dlu_samples_test.cc
    k_sigma_calibrator_test.cc
    window_validity_test.cc
    adaptive_conformal_scale_test.cc
    dlu_validity_calibration_test.cc
    disturbance_learning_unit_test.cc
    gaussian_mlp_policy_test.cc
    learning_controller_test.cc
    policy_checkpoint_test.cc
  DEPS skyshield::learning)
target_compile_definitions(learning_test PRIVATE
  SKYSHIELD_LEARNING_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden/learning")

skyshield_add_benchmark(learning_benchmark SOURCES learning_benchmark.cc DEPS skyshield::learning)
