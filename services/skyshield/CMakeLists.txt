# The operator's CLI: a DDS-free core library (testable alone) and the `skyshield` executable.
add_library(skyshield_cli STATIC local_stack.cc verify_case.cc)
target_include_directories(skyshield_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyshield_cli PUBLIC skyshield::shield skyshield::control skyshield::dynamics
                                           skyshield::util nlohmann_json::nlohmann_json)

add_executable(skyshield main.cc verify_command.cc dlu_command.cc up_command.cc)
target_link_libraries(skyshield PRIVATE skyshield_cli skyshield::learning CLI11::CLI11)
