skyshield_add_test(control_test
  SOURCES
    discrete_algebraic_riccati_equation_test.cc
    linear_quadratic_regulator_test.cc
    lqr_backup_controller_test.cc
    matrix_checks_test.cc
  DEPS skyshield::control nlohmann_json::nlohmann_json)
# Golden data made by tests/golden/control/make_dare_golden.py (scipy), read at run time.
target_compile_definitions(control_test PRIVATE
  SKYSHIELD_CONTROL_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden/control")

skyshield_add_benchmark(control_benchmark
  SOURCES control_benchmark.cc
  DEPS skyshield::control)
