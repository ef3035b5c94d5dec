skyshield_add_library(config
  SOURCES
    proto/scenario.proto
    scenario_loader.cc
  DEPS skyshield::sim skyshield::mission skyshield::shield skyshield::learning skyshield::control
       skyshield::dynamics skyshield::zonotope skyshield::util protobuf::libprotobuf Eigen3::Eigen)

# The scenario schema is compiled into the build tree, <build>/generated/config/proto/, so the header
# is included as "config/proto/scenario.pb.h" (as common/learning does for its checkpoint schema).
set(SKYSHIELD_CONFIG_PROTO_OUT ${PROJECT_BINARY_DIR}/generated/config/proto)
file(MAKE_DIRECTORY ${SKYSHIELD_CONFIG_PROTO_OUT})
protobuf_generate(TARGET skyshield_config LANGUAGE cpp APPEND_PATH
                  PROTOC_OUT_DIR ${SKYSHIELD_CONFIG_PROTO_OUT})
target_include_directories(skyshield_config PUBLIC ${PROJECT_BINARY_DIR}/generated)
# Generated code is not ours to keep warning-free.
set_source_files_properties(${SKYSHIELD_CONFIG_PROTO_OUT}/scenario.pb.cc PROPERTIES COMPILE_OPTIONS "-w")
