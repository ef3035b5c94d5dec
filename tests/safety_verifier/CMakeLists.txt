skyshield_add_test(safety_verifier_test
  SOURCES safety_verifier_core_test.cc safety_verifier_hostile_test.cc
  DEPS safety_verifier_core)

# A synthetic run of the verifier (the live node's timing simulated), for the replay driver's tests here and for
# `skyshield replay`'s tests and benchmark in tests/skyshield.
add_library(safety_verifier_test_support STATIC synthetic_run.cc)
target_include_directories(safety_verifier_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safety_verifier_test_support PUBLIC safety_verifier_replay skyshield::config)

skyshield_add_test(safety_verifier_replay_test
  SOURCES recording_replay_test.cc
  DEPS safety_verifier_test_support)
target_compile_definitions(safety_verifier_replay_test PRIVATE SKYSHIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
