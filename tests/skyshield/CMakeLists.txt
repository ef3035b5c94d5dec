# The operator's CLI (services/skyshield): one test folder for its commands, as the source has one folder.
# Unit tests run the commands' code in-process or the built `skyshield` executable; the DDS ones run real
# processes on a domain of their own (loopback, DomainLease).

# `skyshield verify`: cases, exit codes and messages of the executable; `--mode` and the local stack's mode flags.
skyshield_add_test(skyshield_cli_test
  SOURCES verify_case_test.cc mode_option_test.cc
  DEPS skyshield_cli)
target_compile_definitions(skyshield_cli_test PRIVATE
  SKYSHIELD_CLI_PATH="$<TARGET_FILE:skyshield>" SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(skyshield_cli_test skyshield)

# `skyshield report` on synthetic run directories (tests/report's support): exit codes and messages.
skyshield_add_test(skyshield_report_command_test
  SOURCES report_command_test.cc
  DEPS skyshield_experiment_dds report_test_support)

# `skyshield fly` in-process: summaries, traces, envelope calibration, bad input.
skyshield_add_test(fly_command_test
  SOURCES fly_command_test.cc
  DEPS skyshield_fly)
target_compile_definitions(fly_command_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `skyshield dlu`: its code compiled against a bare CLI::App, on the synthetic flight of tests/learning.
skyshield_add_test(dlu_command_test
  SOURCES
    dlu_command_test.cc
    ${PROJECT_SOURCE_DIR}/services/skyshield/dlu_command.cc
  DEPS skyshield::report CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(dlu_command_test PRIVATE ${PROJECT_SOURCE_DIR}/services ${PROJECT_SOURCE_DIR}/tests/learning)

# record, replay and top: replay's command on recordings of a synthetic run (tests/safety_verifier's support),
# top's aggregation and rendering, record's stop rule.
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

skyshield_add_benchmark(skyshield_tools_benchmark SOURCES skyshield_tools_benchmark.cc DEPS skyshield_tools_dds safety_verifier_test_support)
target_compile_definitions(skyshield_tools_benchmark PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `skyshield identify`: trace and state parsing, exit codes, and τ from a `skyshield fly --trace` of the small canyon.
skyshield_add_test(identify_command_test
  SOURCES identify_command_test.cc
  DEPS skyshield_identify skyshield_fly)
target_compile_definitions(identify_command_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
