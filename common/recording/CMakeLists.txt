# The recording format of `skyshield record` / `skyshield replay`: DDS-free (samples are opaque CDR bytes;
# common/dds/recording_codec decodes them).
skyshield_add_library(recording
  SOURCES
    proto/recording.proto
    recording_format.cc
    recording_reader.cc
    recording_writer.cc
  DEPS protobuf::libprotobuf)

# The schema is compiled into the build tree, <build>/generated/recording/proto/, so the header is included
# as "recording/proto/recording.pb.h" (as common/learning and common/config do for theirs).
set(SKYSHIELD_RECORDING_PROTO_OUT ${PROJECT_BINARY_DIR}/generated/recording/proto)
file(MAKE_DIRECTORY ${SKYSHIELD_RECORDING_PROTO_OUT})
protobuf_generate(TARGET skyshield_recording LANGUAGE cpp APPEND_PATH
                  PROTOC_OUT_DIR ${SKYSHIELD_RECORDING_PROTO_OUT})
target_include_directories(skyshield_recording PUBLIC ${PROJECT_BINARY_DIR}/generated)
# Generated code is not ours to keep warning-free.
set_source_files_properties(${SKYSHIELD_RECORDING_PROTO_OUT}/recording.pb.cc PROPERTIES COMPILE_OPTIONS "-w")
