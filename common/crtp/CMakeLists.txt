# common/crtp: the Crazyflie CRTP codec (no DDS): framing, commander, localization, log, param, link and
# platform packets, the Crazyradio reply, log value unpacking and the thrust map. Facts and sources in each header.
skyshield_add_library(crtp
  SOURCES crtp_packet.cc crazyradio_reply.cc commander_packets.cc localization_packets.cc half_float.cc
          toc_strings.cc log_packets.cc log_value_decoder.cc param_packets.cc link_packets.cc thrust_model.cc)
