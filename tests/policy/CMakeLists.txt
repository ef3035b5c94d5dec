skyshield_add_test(policy_test
  SOURCES policy_core_test.cc
  DEPS policy_core)

# The scenario mapping (needs the config library and with it sim and mission): its own executable.
skyshield_add_test(policy_config_test
  SOURCES policy_config_test.cc
  DEPS policy_config)

skyshield_add_benchmark(policy_benchmark
  SOURCES policy_benchmark.cc
  DEPS policy_core)
