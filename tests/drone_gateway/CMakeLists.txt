skyshield_add_test(drone_gateway_test
  SOURCES drone_gateway_core_test.cc
  DEPS drone_gateway_core)

# The scenario mapping (needs the config library): its own executable.
skyshield_add_test(drone_gateway_config_test
  SOURCES drone_gateway_config_test.cc
  DEPS drone_gateway_config)

# The Crazyflie backend over in-process links to the simulated copter (no sockets).
skyshield_add_test(crazyflie_backend_test
  SOURCES crazyflie_backend_test.cc
  DEPS drone_gateway_config skyshield::crtp_sim skyshield::radio)
