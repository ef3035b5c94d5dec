# common/dds recording codec: every topic type round-trips through a recording's CDR bytes; bad bytes are refused.
skyshield_add_test(recording_codec_test
  SOURCES recording_codec_test.cc
  DEPS skyshield::recording_codec)
