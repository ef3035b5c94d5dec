# common/report: the manifest's validation, summary.json's objects, the figures, and the report from a run
# directory alone (synthetic recordings in the recorder's format; figures decoded and parsed); the DLU replay.
find_package(PkgConfig REQUIRED)
pkg_check_modules(REPORT_TEST_LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(REPORT_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)

# Run directories: checks of a written one, and synthetic ones (recordings written with the recording codec).
add_library(report_test_support STATIC run_dir_checks.cc)
target_include_directories(report_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(report_test_support PUBLIC metrics_test_support skyshield::report skyshield::recording_codec GTest::gtest
                                                 PkgConfig::REPORT_TEST_LIBXML2 PkgConfig::REPORT_TEST_CAIRO)

skyshield_add_test(report_test
  SOURCES experiment_figures_test.cc experiment_manifest_test.cc experiment_report_test.cc number_format_test.cc
          recordings_manifest_test.cc summary_json_test.cc
  DEPS report_test_support)

# The `skyshield dlu` replay on the learning tests' synthetic flights.
skyshield_add_test(dlu_replay_test
  SOURCES dlu_replay_test.cc
  DEPS skyshield::report)
target_include_directories(dlu_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/learning)

# The price of honesty's re-decision against the live verifier core's verdicts (synthetic runs of
# tests/safety_verifier).
skyshield_add_test(price_of_honesty_test
  SOURCES price_of_honesty_test.cc
  DEPS skyshield::report safety_verifier_test_support)
target_compile_definitions(price_of_honesty_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Analysis tool (not a test): the canyon safe ratio against verdict validity for fixed boxes and for the DLU's
# μ̂ ± kσ̂ at several k, by re-deciding an experiment's recorded flights offline. Run
#   build/tests/report/price_of_honesty RUN_DIR [mode]
add_executable(price_of_honesty price_of_honesty_main.cc)
target_link_libraries(price_of_honesty PRIVATE skyshield::report skyshield::recording_codec skyshield::metrics skyshield::shield
                                               skyshield::config)
