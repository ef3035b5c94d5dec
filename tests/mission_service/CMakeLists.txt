skyshield_add_test(mission_service_test
  SOURCES mission_core_test.cc
  DEPS mission_core)
