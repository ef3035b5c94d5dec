skyshield_add_test(mission_service_test
  SOURCES mission_core_test.cc
  DEPS mission_core)

# The scenario mapping (needs the config library): its own executable.
skyshield_add_test(mission_config_test
  SOURCES mission_config_test.cc
  DEPS mission_config)
