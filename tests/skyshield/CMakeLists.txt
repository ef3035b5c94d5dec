skyshield_add_test(skyshield_cli_test
  SOURCES verify_case_test.cc
  DEPS skyshield_cli)
target_compile_definitions(skyshield_cli_test PRIVATE
  SKYSHIELD_CLI_PATH="$<TARGET_FILE:skyshield>" SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(skyshield_cli_test skyshield)

# `skyshield report` on synthetic run directories (tests/report's support): exit codes and messages.
skyshield_add_test(skyshield_report_command_test
  SOURCES report_command_test.cc
  DEPS skyshield_experiment_dds report_test_support)
