add_library(mission_core STATIC mission_core.cc)
target_include_directories(mission_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(mission_core PUBLIC skyshield::mission skyshield::loop)

# The scenario mapping: the flight plan and the world.
add_library(mission_config STATIC mission_config.cc)
target_link_libraries(mission_config PUBLIC mission_core skyshield::config)

add_library(mission_node STATIC mission_node.cc)
target_link_libraries(mission_node PUBLIC mission_core skyshield::dds)

add_executable(mission main.cc)
target_link_libraries(mission PRIVATE mission_node mission_config CLI11::CLI11 spdlog::spdlog)
