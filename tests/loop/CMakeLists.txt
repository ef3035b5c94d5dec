# common/loop: validation of samples crossing the network and the sequence gate.
skyshield_add_test(loop_test
  SOURCES loop_validation_test.cc
  DEPS skyshield::loop)
