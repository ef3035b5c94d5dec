skyshield_add_test(policy_test
  SOURCES policy_core_test.cc
  DEPS policy_core)
