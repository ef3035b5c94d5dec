skyshield_add_test(sim_test
  SOURCES
    random_source_test.cc
    rk4_test.cc
    prism_distance_test.cc
    world_test.cc
    disturbance_field_test.cc
    alpha_beta_filter_test.cc
    simulated_drone_test.cc
    disturbance_envelope_test.cc
    closed_loop_flight_test.cc
  DEPS skyshield::sim skyshield::config skyshield::dynamics)
target_compile_definitions(sim_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The `skyshield fly` sub-command's code lives in services/skyshield (wired into the CLI there); it is
# compiled and tested here on its own.
skyshield_add_test(fly_command_test
  SOURCES
    fly_command_test.cc
    ${PROJECT_SOURCE_DIR}/services/skyshield/fly_command.cc
  DEPS skyshield::config skyshield::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(fly_command_test PRIVATE ${PROJECT_SOURCE_DIR}/services/skyshield)
target_compile_definitions(fly_command_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

skyshield_add_benchmark(sim_benchmark SOURCES sim_benchmark.cc DEPS skyshield::sim skyshield::config)
target_compile_definitions(sim_benchmark PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
