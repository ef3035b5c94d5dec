# The disturbance predictor service: the disturbance learning unit (paper §IV-C) on the bus. A DDS-free core
# (testable alone), the scenario mapping, the DDS node and the `disturbance_predictor` executable.
add_library(disturbance_predictor_core STATIC disturbance_predictor_core.cc)
target_include_directories(disturbance_predictor_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(disturbance_predictor_core PUBLIC skyshield::learning skyshield::dynamics skyshield::loop skyshield::sim
                                                        skyshield::util)

add_library(disturbance_predictor_config STATIC disturbance_predictor_config.cc)
target_link_libraries(disturbance_predictor_config PUBLIC disturbance_predictor_core skyshield::config)

add_library(disturbance_predictor_node STATIC disturbance_predictor_node.cc)
target_link_libraries(disturbance_predictor_node PUBLIC disturbance_predictor_core skyshield::dds)

add_executable(disturbance_predictor main.cc)
target_link_libraries(disturbance_predictor PRIVATE disturbance_predictor_node disturbance_predictor_config CLI11::CLI11
                                                    spdlog::spdlog)
