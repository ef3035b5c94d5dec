# common/crtp: byte-exact vectors, round trips and refusals of every CRTP packet.
skyshield_add_test(crtp_test
  SOURCES crtp_packet_test.cc crazyradio_reply_test.cc commander_packets_test.cc thrust_unlock_test.cc
          localization_packets_test.cc half_float_test.cc log_packets_test.cc log_value_decoder_test.cc
          param_packets_test.cc link_packets_test.cc thrust_model_test.cc
  DEPS skyshield::crtp)
