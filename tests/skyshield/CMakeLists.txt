skyshield_add_test(skyshield_cli_test
  SOURCES verify_case_test.cc
  DEPS skyshield_cli)
target_compile_definitions(skyshield_cli_test PRIVATE
  SKYSHIELD_CLI_PATH="$<TARGET_FILE:skyshield>" SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(skyshield_cli_test skyshield)
