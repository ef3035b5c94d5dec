skyshield_add_library(mission
  SOURCES
    flight_plan_config.cc
    flight_plan.cc
  DEPS skyshield::dynamics Eigen3::Eigen)
