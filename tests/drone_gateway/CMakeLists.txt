skyshield_add_test(drone_gateway_test
  SOURCES drone_gateway_core_test.cc
  DEPS drone_gateway_core)
