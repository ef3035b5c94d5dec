skyshield_add_test(shield_test
  SOURCES action_replacement_test.cc bounds_floor_test.cc feedback_recoverable_sets_test.cc reachability_shield_recovery_sets_test.cc
    reachability_shield_test.cc reachable_sets_test.cc
  DEPS skyshield::shield skyshield::dynamics glpk::glpk)
skyshield_add_benchmark(shield_benchmark
  SOURCES shield_benchmark.cc
  DEPS skyshield::shield skyshield::dynamics)
# Replaces malloc, calloc and realloc to count allocations per decision: its own executable. Not in the
# sanitizer build, whose AddressSanitizer owns those functions (and whose counts would be its own).
if(NOT SKYSHIELD_SANITIZE)
  skyshield_add_test(shield_allocation_test
    SOURCES reachability_shield_allocation_test.cc
    DEPS skyshield::shield)
endif()
