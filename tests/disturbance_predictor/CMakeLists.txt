skyshield_add_test(disturbance_predictor_test
  SOURCES disturbance_predictor_core_test.cc
  DEPS disturbance_predictor_core)

# The scenario mapping (needs the config library and with it sim and mission): its own executable.
skyshield_add_test(disturbance_predictor_config_test
  SOURCES disturbance_predictor_config_test.cc
  DEPS disturbance_predictor_config)

skyshield_add_benchmark(disturbance_predictor_benchmark
  SOURCES disturbance_predictor_benchmark.cc
  DEPS disturbance_predictor_core)
