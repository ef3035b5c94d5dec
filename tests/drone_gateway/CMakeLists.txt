skyshield_add_test(drone_gateway_test
  SOURCES drone_gateway_core_test.cc
  DEPS drone_gateway_core)

# The scenario mapping (needs the config library): its own executable.
skyshield_add_test(drone_gateway_config_test
  SOURCES drone_gateway_config_test.cc
  DEPS drone_gateway_config)
