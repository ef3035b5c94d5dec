skyshield_add_library(shield
  SOURCES
    action_replacement.cc
    block_structure.cc
    bounds_floor.cc
    feedback_recoverable_sets.cc
    reachability_shield.cc
    reachable_sets.cc
    safety_verdict.cc
    shield_params.cc
  DEPS skyshield::polytope skyshield::zonotope skyshield::control skyshield::dynamics Eigen3::Eigen)
