# common/dds. Unit: the malformed-payload count of CountingPubSubType, the IDL's bounds at the encoder, the chaos
# test's fault hook (no network).
skyshield_add_test(dds_test
  SOURCES codec_bounds_test.cc counting_pub_sub_type_test.cc test_faults_test.cc
  DEPS skyshield::dds)

# The service skeleton on a real DDS domain of its own (loopback, a DomainLease).
skyshield_add_test(dds_service_node_test
  SOURCES service_node_test.cc
  DEPS skyshield::dds
  LABEL integration)
target_include_directories(dds_service_node_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)

# common/dds recording codec: every topic type round-trips through a recording's CDR bytes; bad bytes are refused.
skyshield_add_test(recording_codec_test
  SOURCES recording_codec_test.cc
  DEPS skyshield::recording_codec)

# What DDS tools see of a service's participant: name, properties, statistics writers (a leased domain).
skyshield_add_test(dds_participant_discovery_test
  SOURCES participant_discovery_test.cc
  DEPS skyshield::dds
  LABEL integration)
target_include_directories(dds_participant_discovery_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)

# HealthReader: a report is taken only from a writer in the named service's health partition (a leased domain).
skyshield_add_test(dds_health_reader_test
  SOURCES health_reader_test.cc
  DEPS skyshield::dds
  LABEL integration)
target_include_directories(dds_health_reader_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)

# TypedReader::lost(): a slow deep-history reader of a KEEP_LAST 1 topic loses superseded samples, and SAMPLE_LOST
# counts each (default.xml; a leased domain).
skyshield_add_test(dds_typed_reader_lost_test
  SOURCES typed_reader_lost_test.cc
  DEPS skyshield::dds
  LABEL integration)
target_include_directories(dds_typed_reader_lost_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
