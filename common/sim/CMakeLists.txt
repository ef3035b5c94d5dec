skyshield_add_library(sim
  SOURCES
    random_source.cc
    prism_distance.cc
    world.cc
    disturbance_field.cc
    sim_config.cc
    simulated_drone.cc
    disturbance_envelope.cc
    closed_loop_flight.cc
    fixed_box_calibration.cc
  DEPS skyshield::estimation skyshield::mission skyshield::control skyshield::dynamics skyshield::zonotope Eigen3::Eigen)
