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

# The gateway's mocap_pose reader over real DDS (a leased domain): poses reach the backend, others are refused.
skyshield_add_test(drone_gateway_mocap_dds_test
  SOURCES drone_gateway_mocap_dds_test.cc
  DEPS drone_gateway_node
  LABEL integration)
target_include_directories(drone_gateway_mocap_dds_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
