# common/radio: URIs (byte-exact refusals), UDP over 127.0.0.1 with ephemeral ports, the in-process pair and
# fault injection, the Crazyradio protocol as pure functions. Nothing here needs a Crazyradio.
skyshield_add_test(radio_test
  SOURCES link_faults_text_test.cc link_uri_test.cc packet_queue_test.cc udp_link_test.cc in_process_link_test.cc
          crazyradio_protocol_test.cc crazyradio_link_test.cc crazyradio_worker_test.cc
  DEPS skyshield::radio)
