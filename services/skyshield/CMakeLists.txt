# The operator's CLI: a DDS-free core library (testable alone) and the `skyshield` executable.
add_library(skyshield_cli STATIC local_stack.cc mode_option.cc verify_case.cc)
target_include_directories(skyshield_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyshield_cli PUBLIC skyshield::config skyshield::shield skyshield::control skyshield::dynamics
                                           skyshield::util nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(skyshield main.cc verify_command.cc dlu_command.cc up_command.cc)
target_link_libraries(skyshield PRIVATE skyshield_cli skyshield::learning CLI11::CLI11)
target_compile_definitions(skyshield PRIVATE SKYSHIELD_VERSION="${PROJECT_VERSION}")

# Recording, replay and top: the DDS-free parts (replay against the verifier core, top's aggregation and
# rendering, record's stop rule), testable alone …
add_library(skyshield_tools STATIC flight_metrics.cc recording_replay.cc recording_samples.cc recording_stop_rule.cc top_model.cc top_view.cc)
target_include_directories(skyshield_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyshield_tools PUBLIC safety_verifier_config skyshield::config skyshield::loop skyshield::util
                                             nlohmann_json::nlohmann_json)
# … and the parts that meet DDS: the recording codec and the three commands.
add_library(skyshield_tools_dds STATIC recording_codec.cc record_command.cc replay_command.cc top_command.cc)
target_link_libraries(skyshield_tools_dds PUBLIC skyshield_tools skyshield::recording skyshield::dds CLI11::CLI11)
target_compile_definitions(skyshield_tools_dds PRIVATE SKYSHIELD_VERSION="${PROJECT_VERSION}")
target_link_libraries(skyshield PRIVATE skyshield_tools_dds)

# `skyshield fly`: in-process, or through the services (fly_dds.cc) with the summary from the recording.
add_library(skyshield_fly STATIC fly_command.cc fly_dds.cc)
target_include_directories(skyshield_fly PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyshield_fly PUBLIC skyshield_tools_dds skyshield_cli skyshield::config skyshield::sim skyshield::mission)
target_link_libraries(skyshield PRIVATE skyshield_fly)

# `skyshield experiment` and `skyshield report`: the DDS-free measures, figures and page of an experiment …
add_library(skyshield_experiment STATIC experiment_analysis.cc experiment_figures.cc experiment_manifest.cc experiment_page.cc
                                        experiment_progress.cc experiment_report.cc flight_trace.cc safe_ratio_grid.cc)
target_include_directories(skyshield_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyshield_experiment PUBLIC skyshield_tools skyshield::config skyshield::dynamics skyshield::learning
                                                  skyshield::mission skyshield::plot skyshield::util)
# … and the commands: flights through LocalStack with a live progress line, recordings decoded for the report.
add_library(skyshield_experiment_dds STATIC experiment_command.cc report_command.cc)
target_link_libraries(skyshield_experiment_dds PUBLIC skyshield_experiment skyshield_tools_dds skyshield_cli CLI11::CLI11)
target_link_libraries(skyshield PRIVATE skyshield_experiment_dds)
