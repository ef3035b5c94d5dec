# libFuzzer targets for the decoders of untrusted bytes (README "Fuzzing"; run them with deploy/fuzz.sh). Added
# only with -DSKYSHIELD_FUZZ=ON and clang: the top-level CMakeLists.txt then compiles every library with ASan,
# UBSan and libFuzzer's coverage; here each fuzz executable also links libFuzzer's main. Not part of ctest.

# skyshield_add_fuzzer(<name> SOURCES ... DEPS ...): a libFuzzer executable <name>, its seed corpus in
# tests/fuzz/corpus/<name>.
function(skyshield_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

skyshield_add_fuzzer(fuzz_cdr_decode SOURCES cdr_decode_fuzzer.cc cdr_fuzz_topics.cc loop_sample_check.cc
                     DEPS skyshield::recording_codec skyshield::loop)
skyshield_add_fuzzer(fuzz_recording_reader SOURCES recording_reader_fuzzer.cc DEPS skyshield::recording)
skyshield_add_fuzzer(fuzz_scenario_loader SOURCES scenario_loader_fuzzer.cc DEPS skyshield::config)
skyshield_add_fuzzer(fuzz_verify_case SOURCES verify_case_fuzzer.cc DEPS skyshield_cli)
skyshield_add_fuzzer(fuzz_dlu_csv SOURCES dlu_csv_fuzzer.cc DEPS skyshield::report)
skyshield_add_fuzzer(fuzz_dlu_config SOURCES dlu_config_fuzzer.cc DEPS skyshield::report)
skyshield_add_fuzzer(fuzz_crtp_decode SOURCES crtp_decode_fuzzer.cc DEPS skyshield::crtp)

# The seeds of fuzz_cdr_decode (one valid sample per topic) and fuzz_recording_reader (a small recording):
#   build-fuzz/tests/fuzz/fuzz_seed_writer tests/fuzz/corpus
add_executable(fuzz_seed_writer fuzz_seed_writer.cc cdr_fuzz_topics.cc loop_sample_check.cc)
target_link_libraries(fuzz_seed_writer PRIVATE skyshield::recording_codec skyshield::recording skyshield::loop)
