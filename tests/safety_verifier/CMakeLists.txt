skyshield_add_test(safety_verifier_test
  SOURCES safety_verifier_core_test.cc
  DEPS safety_verifier_core)
