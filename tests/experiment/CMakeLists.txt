# `skyshield experiment` and `skyshield report` (services/skyshield/experiment_*): the paper's measures on
# hand-computed synthetic flights, the manifest's validation, the report from a run directory alone (figures
# decoded and parsed), and — on real DDS — short experiments through the services.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EXPERIMENT_TEST_LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(EXPERIMENT_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(experiment_test_support STATIC run_dir_checks.cc synthetic_flight.cc)
target_include_directories(experiment_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(experiment_test_support PUBLIC skyshield_experiment GTest::gtest PkgConfig::EXPERIMENT_TEST_LIBXML2
                                                     PkgConfig::EXPERIMENT_TEST_CAIRO)
target_compile_definitions(experiment_test_support PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

skyshield_add_test(experiment_test
  SOURCES
    experiment_analysis_test.cc
    experiment_figures_test.cc
    experiment_manifest_test.cc
    experiment_report_test.cc
    safe_ratio_grid_test.cc
  DEPS skyshield_experiment_dds experiment_test_support)

skyshield_add_test(experiment_integration_test
  SOURCES experiment_command_test.cc
  DEPS skyshield_experiment experiment_test_support
  LABEL integration
  TIMEOUT 600)
target_include_directories(experiment_integration_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(experiment_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(experiment_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)
