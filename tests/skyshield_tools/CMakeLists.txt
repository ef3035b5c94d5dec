# The operator tools on recordings and live samples (services/skyshield: record, replay, top): replay's command
# on recordings of a synthetic run (tests/safety_verifier), top's aggregation and rendering, record's stop rule.
# Real-DDS runs of the full loop are in tests/integration.
skyshield_add_test(skyshield_tools_test
  SOURCES
    replay_command_test.cc
    recording_stop_rule_test.cc
    record_command_test.cc
    top_model_test.cc
    top_view_test.cc
  DEPS skyshield_tools_dds safety_verifier_test_support)
target_compile_definitions(skyshield_tools_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# record and top on a real DDS domain of their own (loopback).
skyshield_add_test(skyshield_tools_dds_test
  SOURCES record_top_dds_test.cc
  DEPS skyshield_tools_dds
  LABEL integration)
target_compile_definitions(skyshield_tools_dds_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

skyshield_add_benchmark(skyshield_tools_benchmark SOURCES skyshield_tools_benchmark.cc DEPS skyshield_tools_dds safety_verifier_test_support)
target_compile_definitions(skyshield_tools_benchmark PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
