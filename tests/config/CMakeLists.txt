skyshield_add_test(config_test
  SOURCES scenario_loader_test.cc
  DEPS skyshield::config)
target_compile_definitions(config_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
