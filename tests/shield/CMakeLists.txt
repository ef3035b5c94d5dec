skyshield_add_test(shield_test
  SOURCES action_replacement_test.cc bounds_floor_test.cc feedback_recoverable_sets_test.cc reachability_shield_recovery_sets_test.cc
    reachability_shield_test.cc reachable_sets_test.cc
  DEPS skyshield::shield skyshield::dynamics glpk::glpk)
skyshield_add_benchmark(shield_benchmark
  SOURCES shield_benchmark.cc
  DEPS skyshield::shield skyshield::dynamics)
# Replaces the global operator new to count allocations per decision: its own executable.
skyshield_add_test(shield_allocation_test
  SOURCES reachability_shield_allocation_test.cc
  DEPS skyshield::shield)
