skyshield_add_test(sim_test
  SOURCES
    random_source_test.cc
    rk4_test.cc
    prism_distance_test.cc
    world_test.cc
    disturbance_field_test.cc
    simulated_drone_test.cc
    disturbance_envelope_test.cc
    fixed_box_calibration_test.cc
    closed_loop_flight_test.cc
  DEPS skyshield::sim skyshield::config skyshield::dynamics)
target_compile_definitions(sim_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The `skyshield fly` sub-command lives in services/skyshield (library skyshield_fly).
skyshield_add_benchmark(sim_benchmark SOURCES sim_benchmark.cc DEPS skyshield::sim skyshield::config)
target_compile_definitions(sim_benchmark PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Analysis tool (not a test): where the canyon's per-step disturbance w_t comes from, what it does
# to the restrictive shield, and how the DLU covers it in the closed loop. Run
#   build/tests/sim/disturbance_budget [--seeds 5] [budget|verdict|restrictive|coverage|all]
add_executable(disturbance_budget disturbance_budget_main.cc)
target_link_libraries(disturbance_budget PRIVATE skyshield::sim skyshield::config skyshield::shield
                      skyshield::learning skyshield::control skyshield::dynamics)
target_compile_definitions(disturbance_budget PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
