# The host side of a Crazyflie over a CRTP link: connect sequence, log TOC (cached by CRC), log stream, params,
# setpoints. DDS-free; the drone gateway's Crazyflie backend uses it.
skyshield_add_library(crazyflie
  SOURCES crazyflie_client.cc log_toc.cc
  DEPS skyshield::crtp Eigen3::Eigen)
