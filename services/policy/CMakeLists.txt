# The policy service: the learning controller (paper §IV-B) on the bus. A DDS-free core (testable alone), the
# scenario mapping, the DDS node and the `policy` executable.
add_library(policy_core STATIC policy_core.cc)
target_include_directories(policy_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(policy_core PUBLIC skyshield::learning skyshield::control skyshield::dynamics skyshield::loop
                                         skyshield::util)

add_library(policy_config STATIC policy_config.cc)
target_link_libraries(policy_config PUBLIC policy_core skyshield::config)

add_library(policy_node STATIC policy_node.cc)
target_link_libraries(policy_node PUBLIC policy_core skyshield::dds)

add_executable(policy main.cc)
target_link_libraries(policy PRIVATE policy_node policy_config CLI11::CLI11 spdlog::spdlog)
