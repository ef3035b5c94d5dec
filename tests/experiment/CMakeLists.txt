# `skyshield experiment` on real DDS: short experiments through the services, their run directories checked
# (tests/report's support) and two runs with the same seeds compared.
skyshield_add_test(experiment_integration_test
  SOURCES experiment_command_test.cc
  DEPS report_test_support
  LABEL integration
  TIMEOUT 600)
target_include_directories(experiment_integration_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(experiment_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(experiment_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)
