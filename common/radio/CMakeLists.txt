# common/radio: the host's CRTP links (Crazyradio over libusb-1.0, UDP, in-process with fault injection), the
# copter's end (UDP, in-process), link URIs and the Crazyradio scan. Facts and sources in each header.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET GLOBAL libusb-1.0)
skyshield_add_library(radio
  SOURCES link_uri.cc packet_queue.cc udp_link.cc in_process_link.cc crazyradio_protocol.cc crazyradio_link.cc
          open_link.cc link_faults_text.cc
  DEPS skyshield::crtp PkgConfig::LIBUSB)
find_package(Threads REQUIRED)
target_link_libraries(skyshield_radio PUBLIC Threads::Threads)
