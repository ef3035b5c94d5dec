# Topic types generated from idl/skyshield.idl by fastddsgen at build time, into the build tree.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SKYSHIELD_IDL ${PROJECT_SOURCE_DIR}/idl/skyshield.idl)
set(SKYSHIELD_MSG_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/dds/msg)
set(SKYSHIELD_MSG_SOURCES ${SKYSHIELD_MSG_DIR}/skyshield.cxx ${SKYSHIELD_MSG_DIR}/skyshieldPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${SKYSHIELD_MSG_SOURCES} ${SKYSHIELD_MSG_DIR}/skyshield.h ${SKYSHIELD_MSG_DIR}/skyshieldPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SKYSHIELD_MSG_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${SKYSHIELD_MSG_DIR} ${SKYSHIELD_IDL}
  DEPENDS ${SKYSHIELD_IDL}
  COMMENT "fastddsgen ${SKYSHIELD_IDL}"
  VERBATIM)
add_library(skyshield_msgs STATIC ${SKYSHIELD_MSG_SOURCES})
add_library(skyshield::msgs ALIAS skyshield_msgs)
# Generated code is not ours to warn about.
target_compile_options(skyshield_msgs PRIVATE -w)
target_include_directories(skyshield_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(skyshield_msgs PUBLIC fastcdr fastrtps)

skyshield_add_library(dds
  SOURCES codec.cc health_publisher.cc health_reader.cc participant.cc peer_log.cc qos_profiles.cc service_node.cc service_runtime.cc test_faults.cc
  DEPS skyshield::msgs skyshield::loop skyshield::util skyshield::security fastrtps fastcdr CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(skyshield_dds PRIVATE SKYSHIELD_QOS_DIR="${PROJECT_SOURCE_DIR}/deploy/qos" SKYSHIELD_VERSION="${PROJECT_VERSION}")

# The recording codec: recorded CDR bytes <-> loop samples, and the validated loader of the tools that compute
# measures from recordings. A target of its own: it needs the recording format, the scenario and the measures'
# LoadedRecording, which the services' DDS adapters above do not.
skyshield_add_library(recording_codec
  SOURCES recording_codec.cc
  DEPS skyshield::dds skyshield::recording skyshield::config skyshield::metrics skyshield::loop)
