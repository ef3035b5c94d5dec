add_library(drone_gateway_core STATIC drone_gateway_core.cc sim_backend.cc)
target_include_directories(drone_gateway_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(drone_gateway_core PUBLIC skyshield::sim skyshield::control skyshield::loop skyshield::util)

# The scenario mapping: the gateway's config and its simulated drone.
add_library(drone_gateway_config STATIC drone_gateway_config.cc)
target_link_libraries(drone_gateway_config PUBLIC drone_gateway_core skyshield::config)

add_library(drone_gateway_node STATIC drone_gateway_node.cc)
target_link_libraries(drone_gateway_node PUBLIC drone_gateway_core skyshield::dds)

add_executable(drone_gateway main.cc)
target_link_libraries(drone_gateway PRIVATE drone_gateway_node drone_gateway_config CLI11::CLI11 spdlog::spdlog)
