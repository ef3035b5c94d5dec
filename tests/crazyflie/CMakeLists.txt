# common/crazyflie: the log TOC cache; the client against the simulated copter over an in-process link.
skyshield_add_test(crazyflie_test
  SOURCES log_toc_test.cc
  DEPS skyshield::crazyflie)
