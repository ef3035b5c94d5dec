# common/crtp_sim: the simulated Crazyflie driven with packets from the codec's encoders, replies read with its
# decoders, on synthetic time.
skyshield_add_test(crtp_sim_test
  SOURCES simulated_copter_test.cc
  DEPS skyshield::crtp_sim)
