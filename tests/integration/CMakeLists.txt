# Real processes, real DDS on loopback, one domain per test (DomainLease).
skyshield_add_test(closed_loop_integration_test
  SOURCES closed_loop_test.cc
  DEPS skyshield_cli skyshield::dds
  LABEL integration
  TIMEOUT 600)
target_include_directories(closed_loop_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(closed_loop_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(closed_loop_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)

skyshield_add_test(rogue_participant_integration_test
  SOURCES rogue_participant_test.cc
  DEPS skyshield_cli skyshield::dds
  LABEL integration
  TIMEOUT 600)
target_include_directories(rogue_participant_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rogue_participant_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(rogue_participant_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)

skyshield_add_test(hostile_participant_integration_test
  SOURCES hostile_participant_test.cc
  DEPS skyshield_cli skyshield::dds
  LABEL integration
  TIMEOUT 600)
target_include_directories(hostile_participant_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hostile_participant_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(hostile_participant_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)

skyshield_add_test(mode_flown_integration_test
  SOURCES mode_flown_test.cc
  DEPS skyshield::recording nlohmann_json::nlohmann_json
  LABEL integration
  TIMEOUT 600)
target_include_directories(mode_flown_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mode_flown_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services")
add_dependencies(mode_flown_integration_test drone_gateway safety_verifier policy disturbance_predictor mission skyshield)

# Nothing leaves the machine: a whole flight with the default profile moves no network card's counter (in a
# network namespace of the test's own; skipped without root).
add_test(NAME loopback_only_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only_test.sh $<TARGET_FILE:skyshield> ${PROJECT_SOURCE_DIR})
set_tests_properties(loopback_only_integration_test PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)

# Every service's exit codes on bad input (real processes; they fail before joining a domain).
skyshield_add_test(service_exit_codes_integration_test
  SOURCES service_exit_codes_test.cc
  DEPS skyshield::util
  LABEL integration)
target_include_directories(service_exit_codes_integration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(service_exit_codes_integration_test PRIVATE
  SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKYSHIELD_SERVICES_DIR="${PROJECT_BINARY_DIR}/services"
  SKYSHIELD_VERSION="${PROJECT_VERSION}")
add_dependencies(service_exit_codes_integration_test drone_gateway safety_verifier policy disturbance_predictor mission)

# The shield on another machine: three network namespaces as hosts on one bridge, UDP only (README "Across machines").
add_test(NAME multi_host_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multi_host_test.sh $<TARGET_FILE:skyshield> ${PROJECT_SOURCE_DIR})
set_tests_properties(multi_host_integration_test PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# A load generator (not a test): floods every topic for tests/integration/flood_measure.sh.
add_executable(flood_publisher flood_publisher.cc)
target_link_libraries(flood_publisher PRIVATE skyshield::dds CLI11::CLI11)

# Chaos: flights of the small canyon, lockstep and real time, with the verifier, predictor, policy and mission
# killed (SIGKILL) and restarted at random, UDP packets dropped (nftables) and samples delayed (the services'
# test-only SKYSHIELD_TEST_FAULT_DELAY_MS), in a network namespace of the test's own (root; skipped otherwise).
add_test(NAME chaos_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/chaos_test.sh $<TARGET_FILE:skyshield> ${PROJECT_BINARY_DIR}/services ${PROJECT_SOURCE_DIR})
set_tests_properties(chaos_integration_test PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# The radio path: the five services with the gateway's crazyflie backend over udp:// to `skyshield sim-copter` (the
# simulated Crazyflie at the CRTP level): lockstep agreement with the direct backend, real time, injected link
# faults, a lost link, a peer sending random bytes, no Crazyradio (README "Flying a real Crazyflie").
add_test(NAME radio_path_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/radio_path_test.sh $<TARGET_FILE:skyshield> ${PROJECT_SOURCE_DIR})
set_tests_properties(radio_path_integration_test PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE)

# Stopping the stack's supervisor: `fly --stack dds` and `experiment` on SIGTERM stop their services the orderly way
# (the gateway lands); killed outright, they leave none running either (README "Running it").
add_test(NAME stop_request_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_request_test.sh $<TARGET_FILE:skyshield> ${PROJECT_SOURCE_DIR})
set_tests_properties(stop_request_integration_test PROPERTIES LABELS integration TIMEOUT 600)
