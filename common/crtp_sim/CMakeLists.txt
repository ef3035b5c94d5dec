# common/crtp_sim: a simulated Crazyflie at the CRTP level (no DDS): the firmware's answers to the host's packets,
# flown by the simulated drone of common/sim. Firmware sources relied on: simulated_copter.h.
skyshield_add_library(crtp_sim
  SOURCES simulated_copter.cc copter_runner.cc
  DEPS skyshield::crtp skyshield::sim skyshield::util)
find_package(Threads REQUIRED)
target_link_libraries(skyshield_crtp_sim PUBLIC Threads::Threads)
