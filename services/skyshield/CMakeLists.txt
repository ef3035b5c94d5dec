# The operator's CLI: its commands, LocalStack (the services as child processes), the experiment's progress line
# and `top`. The measures and the report it prints live in common/metrics and common/report, the recording codec
# in common/dds, the verifier's replay driver in services/safety_verifier. Headers of services/ are included
# with their folder ("skyshield/fly_command.h") from outside it.
add_library(skyshield_cli STATIC local_stack.cc mode_option.cc stop_request.cc verify_case.cc)
target_include_directories(skyshield_cli PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_cli PUBLIC skyshield::config skyshield::shield skyshield::control skyshield::dynamics
                                           skyshield::util nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(skyshield main.cc verify_command.cc dlu_command.cc up_command.cc)
target_link_libraries(skyshield PRIVATE skyshield_cli skyshield::report CLI11::CLI11)
target_compile_definitions(skyshield PRIVATE SKYSHIELD_VERSION="${PROJECT_VERSION}")

# Record and top: the DDS-free parts (top's aggregation and rendering, record's stop rule), testable alone …
add_library(skyshield_tools STATIC recording_stop_rule.cc top_model.cc top_view.cc)
target_include_directories(skyshield_tools PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_tools PUBLIC skyshield::loop skyshield::report skyshield::util nlohmann_json::nlohmann_json)
# … and the commands that meet DDS: record, replay (the verifier's replay driver on a decoded recording) and top.
add_library(skyshield_tools_dds STATIC record_command.cc replay_command.cc top_command.cc)
target_link_libraries(skyshield_tools_dds PUBLIC skyshield_tools skyshield::recording_codec skyshield::dds safety_verifier_replay
                                                 skyshield::config CLI11::CLI11)
target_compile_definitions(skyshield_tools_dds PRIVATE SKYSHIELD_VERSION="${PROJECT_VERSION}")
target_link_libraries(skyshield PRIVATE skyshield_tools_dds)

# `skyshield fly`: in-process, or through the services (fly_dds.cc) with the summary from the recording.
add_library(skyshield_fly STATIC fly_command.cc fly_dds.cc stack_security.cc)
target_include_directories(skyshield_fly PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_fly PUBLIC skyshield_tools_dds skyshield::dds skyshield_cli skyshield::config skyshield::sim skyshield::mission
                                           skyshield::metrics skyshield::report)
target_link_libraries(skyshield PRIVATE skyshield_fly)

# `skyshield experiment` and `skyshield report`: flights through LocalStack with a live progress line, then the
# report (common/report) from the recordings.
add_library(skyshield_experiment STATIC experiment_progress.cc)
target_include_directories(skyshield_experiment PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_experiment PUBLIC skyshield::config)
add_library(skyshield_experiment_dds STATIC experiment_command.cc report_command.cc)
target_link_libraries(skyshield_experiment_dds PUBLIC skyshield_experiment skyshield::report skyshield::recording_codec
                                                      skyshield_tools_dds skyshield_cli CLI11::CLI11)
target_link_libraries(skyshield PRIVATE skyshield_experiment_dds)

# `skyshield identify`: the attitude lag's time constant (dynamics::IdentifyAttitudeLag) from a trace or a recording.
add_library(skyshield_identify STATIC identify_command.cc)
target_include_directories(skyshield_identify PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_identify PUBLIC skyshield::dynamics skyshield::recording_codec skyshield::config
                                                skyshield::report skyshield::util nlohmann_json::nlohmann_json CLI11::CLI11)
target_link_libraries(skyshield PRIVATE skyshield_identify)

# `skyshield pki init`: the DDS Security files (common/security).
add_library(skyshield_pki STATIC pki_command.cc)
target_include_directories(skyshield_pki PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_pki PUBLIC skyshield::security nlohmann_json::nlohmann_json CLI11::CLI11)
target_link_libraries(skyshield PRIVATE skyshield_pki)

# `skyshield radio scan|check` and `skyshield estop`: the Crazyflie's link without the services (common/radio,
# common/crazyflie).
# `skyshield sim-copter`: the simulated Crazyflie at the protocol level on a UDP port (common/crtp_sim).
add_library(skyshield_radio_cli STATIC radio_command.cc sim_copter_command.cc)
target_include_directories(skyshield_radio_cli PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(skyshield_radio_cli PUBLIC skyshield::radio skyshield::crazyflie skyshield::crtp_sim skyshield::config
                                                 nlohmann_json::nlohmann_json CLI11::CLI11)
target_link_libraries(skyshield PRIVATE skyshield_radio_cli)
