skyshield_add_test(recording_test
  SOURCES
    recording_format_test.cc
    recording_reader_writer_test.cc
  DEPS skyshield::recording)

skyshield_add_benchmark(recording_benchmark SOURCES recording_benchmark.cc DEPS skyshield::recording)
