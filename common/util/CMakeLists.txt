skyshield_add_library(util
  SOURCES json_fields.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
