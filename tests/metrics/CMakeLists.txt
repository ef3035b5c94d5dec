# common/metrics: the paper's measures on hand-computed synthetic flights (safe-ratio grid, flight trace,
# per-flight analysis, per-mode summary).
add_library(metrics_test_support STATIC synthetic_flight.cc)
target_include_directories(metrics_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(metrics_test_support PUBLIC skyshield::metrics skyshield::config)
target_compile_definitions(metrics_test_support PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

skyshield_add_test(metrics_test
  SOURCES flight_analysis_test.cc safe_ratio_grid_test.cc estimate_accuracy_test.cc verdict_validity_test.cc
  DEPS metrics_test_support skyshield::report)
