skyshield_add_library(loop
  SOURCES loop_messages.cc loop_sample.cc loop_validation.cc
  DEPS skyshield::dynamics Eigen3::Eigen)
