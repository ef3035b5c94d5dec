skyshield_add_library(util
  SOURCES csv_text.cc event_loop.cc file_checks.cc json_fields.cc latency_stats.cc number_text.cc process_supervisor.cc run_main.cc shape_text.cc signal_stop.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
