skyshield_add_test(mission_test
  SOURCES flight_plan_test.cc
  DEPS skyshield::mission)
