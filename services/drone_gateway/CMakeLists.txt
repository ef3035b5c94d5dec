add_library(drone_gateway_core STATIC drone_gateway_core.cc sim_backend.cc)
target_include_directories(drone_gateway_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(drone_gateway_core PUBLIC skyshield::sim skyshield::control skyshield::loop skyshield::util)

# The Crazyflie backend: the drone over a CRTP link (common/crazyflie, common/radio).
add_library(drone_gateway_crazyflie STATIC crazyflie_backend.cc)
target_link_libraries(drone_gateway_crazyflie PUBLIC drone_gateway_core skyshield::crazyflie skyshield::radio spdlog::spdlog)

# The scenario mapping: the gateway's config, its simulated drone and its Crazyflie.
add_library(drone_gateway_config STATIC drone_gateway_config.cc)
target_link_libraries(drone_gateway_config PUBLIC drone_gateway_core drone_gateway_crazyflie skyshield::config)

add_library(drone_gateway_node STATIC drone_gateway_node.cc)
target_link_libraries(drone_gateway_node PUBLIC drone_gateway_core skyshield::dds)

add_executable(drone_gateway main.cc)
target_link_libraries(drone_gateway PRIVATE drone_gateway_node drone_gateway_config CLI11::CLI11 spdlog::spdlog)
