add_library(safety_verifier_core STATIC safety_verifier_core.cc)
target_include_directories(safety_verifier_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(safety_verifier_core PUBLIC skyshield::shield skyshield::control skyshield::loop skyshield::util)

add_library(safety_verifier_config STATIC safety_verifier_config.cc)
target_link_libraries(safety_verifier_config PUBLIC safety_verifier_core skyshield::config)

add_library(safety_verifier_node STATIC safety_verifier_node.cc)
target_link_libraries(safety_verifier_node PUBLIC safety_verifier_core skyshield::dds)

add_executable(safety_verifier main.cc)
target_link_libraries(safety_verifier PRIVATE safety_verifier_node safety_verifier_config CLI11::CLI11 spdlog::spdlog)

# The replay driver of `skyshield replay`: the core re-run on a recording's samples (DDS-free).
add_library(safety_verifier_replay STATIC recording_replay.cc)
target_link_libraries(safety_verifier_replay PUBLIC safety_verifier_config skyshield::loop nlohmann_json::nlohmann_json)
