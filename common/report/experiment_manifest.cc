#include "report/experiment_manifest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "util/json_fields.h"

namespace skyshield::report {

namespace {

std::string RequireString(const nlohmann::json& object, const char* key, const std::string& path) {
  const nlohmann::json& value = util::RequireMember(object, key, path);
  if (!value.is_string()) throw util::InputError(util::JoinPath(path, key), "must be a string");
  return value.get<std::string>();
}

/// A path inside the run directory: relative, without "..".
std::string RequireRelativePath(const nlohmann::json& object, const char* key, const std::string& path) {
  const std::string value = RequireString(object, key, path);
  const std::filesystem::path p(value);
  if (value.empty() || p.is_absolute() ||
      std::any_of(p.begin(), p.end(), [](const std::filesystem::path& part) { return part == ".."; })) {
    throw util::InputError(util::JoinPath(path, key), "must be a path inside the run directory, got '" + value + "'");
  }
  return value;
}

}  // namespace

const std::vector<config::ShieldMode>& ExperimentModes() {
  static const std::vector<config::ShieldMode> modes = {config::ShieldMode::kRestrictive, config::ShieldMode::kFixedBox,
                                                        config::ShieldMode::kLearned, config::ShieldMode::kLearnedCalibrated};
  return modes;
}

nlohmann::json ManifestToJson(const ExperimentManifest& m) {
  nlohmann::json flights = nlohmann::json::array();
  for (const metrics::FlightRun& f : m.flights) {
    flights.push_back({{"mode", config::ShieldModeName(f.mode)}, {"index", f.index}, {"seed", f.seed}, {"recording", f.recording}});
  }
  return {{"format_version", ExperimentManifest::kFormatVersion},
          {"scenario_name", m.scenario_name},
          {"scenario_file", m.scenario_file},
          {"created_utc", m.created_utc},
          {"timing", m.timing},
          {"flights", flights}};
}

ExperimentManifest ManifestFromJson(const nlohmann::json& json) {
  util::RequireObject(json, "");
  util::RejectUnknownKeys(json, {"format_version", "scenario_name", "scenario_file", "created_utc", "timing", "flights"}, "");
  if (util::RequireIntegerInRange(util::RequireMember(json, "format_version", ""), 0, 1000, "format_version") !=
      ExperimentManifest::kFormatVersion) {
    throw util::InputError("format_version", "this version reads format " + std::to_string(ExperimentManifest::kFormatVersion));
  }
  ExperimentManifest m;
  m.scenario_name = RequireString(json, "scenario_name", "");
  m.scenario_file = RequireRelativePath(json, "scenario_file", "");
  m.created_utc = RequireString(json, "created_utc", "");
  m.timing = RequireString(json, "timing", "");
  if (m.timing != "lockstep" && m.timing != "real_time") {
    throw util::InputError("timing", "must be lockstep or real_time, got '" + m.timing + "'");
  }
  const nlohmann::json& flights = util::RequireMember(json, "flights", "");
  if (!flights.is_array() || flights.empty()) throw util::InputError("flights", "must be a non-empty array");
  for (size_t i = 0; i < flights.size(); ++i) {
    const std::string path = util::IndexPath("flights", i);
    const nlohmann::json& f = flights[i];
    util::RequireObject(f, path);
    util::RejectUnknownKeys(f, {"mode", "index", "seed", "recording"}, path);
    metrics::FlightRun run;
    const std::string mode = RequireString(f, "mode", path);
    const std::optional<config::ShieldMode> parsed = config::ParseShieldMode(mode);
    if (!parsed) throw util::InputError(util::JoinPath(path, "mode"), "must be restrictive, fixed_box, learned or learned_calibrated, got '" + mode + "'");
    run.mode = *parsed;
    run.index = static_cast<int>(util::RequireIntegerInRange(util::RequireMember(f, "index", path), 0, 100000, util::JoinPath(path, "index")));
    const nlohmann::json& seed = util::RequireMember(f, "seed", path);
    if (!seed.is_number_unsigned()) throw util::InputError(util::JoinPath(path, "seed"), "must be a non-negative integer");
    run.seed = seed.get<uint64_t>();
    run.recording = RequireRelativePath(f, "recording", path);
    for (const metrics::FlightRun& other : m.flights) {
      if (other.mode == run.mode && other.index == run.index) {
        throw util::InputError(path, "a second " + mode + " flight with index " + std::to_string(run.index));
      }
      if (other.recording == run.recording) throw util::InputError(util::JoinPath(path, "recording"), "listed twice: " + run.recording);
    }
    m.flights.push_back(std::move(run));
  }
  return m;
}

ExperimentManifest ReadManifest(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "manifest.json").string();
  std::ifstream in(path);
  if (!in) throw util::InputError("manifest.json", "cannot read " + path + " (not an experiment run directory?)");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw util::InputError("manifest.json", path + " is not JSON: " + e.what());
  }
  return ManifestFromJson(json);
}

void WriteManifest(const std::string& run_dir, const ExperimentManifest& manifest) {
  // Written beside and renamed over the old one: a run killed mid-write keeps the previous manifest.
  const std::string path = (std::filesystem::path(run_dir) / "manifest.json").string();
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << ManifestToJson(manifest).dump(2) << '\n';
    if (!out.flush()) throw std::runtime_error("cannot write " + partial);
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path + ": " + ec.message());
}

}  // namespace skyshield::report
