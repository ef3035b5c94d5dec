#include "report/recordings_manifest.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "util/input_error.h"

namespace skyshield::report {

namespace fs = std::filesystem;

namespace {

std::string UtcOfNanoseconds(int64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1000000000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

bool InsideRunDirectory(const std::string& relative) {
  const fs::path p(relative);
  return !relative.empty() && !p.is_absolute() &&
         std::none_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".."; });
}

}  // namespace

ExperimentManifest ManifestFromRecordings(const std::vector<AdoptedRecording>& recordings) {
  if (recordings.empty()) throw util::InputError("recordings", "no recording given");
  const recording::proto::RecordingHeader& first = recordings.front().header;
  for (size_t i = 0; i < recordings.size(); ++i) {
    const AdoptedRecording& r = recordings[i];
    if (!InsideRunDirectory(r.relative_path)) {
      throw util::InputError::ForFile(r.relative_path, "must be a path inside the run directory");
    }
    for (size_t j = 0; j < i; ++j) {
      if (fs::path(recordings[j].relative_path).lexically_normal() == fs::path(r.relative_path).lexically_normal()) {
        throw util::InputError::ForFile(r.relative_path, "listed twice");
      }
    }
    if (!config::ParseShieldMode(recording::ShieldModeName(r.header.mode()))) {
      throw util::InputError::ForFile(r.relative_path, "its header names no shield mode");
    }
    if (r.header.scenario_text().empty()) {
      throw util::InputError::ForFile(r.relative_path, "its header holds no scenario text (not written by a Skyshield recorder?)");
    }
    if (r.header.scenario_text() != first.scenario_text()) {
      throw util::InputError::ForFile(r.relative_path, "flew another scenario than " + recordings.front().relative_path +
                                                  " (the scenario texts differ); a report compares flights of one scenario");
    }
    if ((r.header.timing() == recording::proto::TIMING_MODE_REAL_TIME) !=
        (first.timing() == recording::proto::TIMING_MODE_REAL_TIME)) {
      throw util::InputError::ForFile(r.relative_path, "was flown with another timing than " + recordings.front().relative_path);
    }
  }
  std::vector<size_t> order(recordings.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return recordings[a].header.start_time_ns() < recordings[b].header.start_time_ns();
  });

  ExperimentManifest m;
  m.scenario_name = first.scenario_name();
  m.created_utc = UtcOfNanoseconds(recordings[order.front()].header.start_time_ns());
  m.timing = first.timing() == recording::proto::TIMING_MODE_REAL_TIME ? "real_time" : "lockstep";
  std::map<config::ShieldMode, int> next_index;
  for (const size_t i : order) {
    metrics::FlightRun run;
    run.mode = *config::ParseShieldMode(recording::ShieldModeName(recordings[i].header.mode()));
    run.index = next_index[run.mode]++;
    run.seed = recordings[i].header.seed();
    run.recording = fs::path(recordings[i].relative_path).lexically_normal().string();
    m.flights.push_back(std::move(run));
  }
  return m;
}

ExperimentManifest AdoptRecordings(const std::string& run_dir, const std::vector<std::string>& recordings) {
  const fs::path dir = fs::weakly_canonical(fs::absolute(run_dir));
  if (fs::exists(dir / "manifest.json")) {
    throw util::InputError::ForFile((dir / "manifest.json").string(),
                           "exists already: this is a run directory (run `skyshield report` on it without --recordings)");
  }
  std::vector<AdoptedRecording> adopted;
  for (const std::string& path : recordings) {
    const fs::path full = fs::weakly_canonical(fs::absolute(path));
    const fs::path relative = full.lexically_relative(dir);
    if (relative.empty() || !InsideRunDirectory(relative.string())) {
      throw util::InputError::ForFile(path, "lies outside the run directory " + dir.string() + " (move or copy it there)");
    }
    try {
      recording::RecordingReader reader(full.string());
      adopted.push_back({relative.string(), reader.header()});
    } catch (const recording::RecordingError& e) {
      throw util::InputError::ForFile(path, std::string("is not a readable recording: ") + e.what());
    }
  }
  ExperimentManifest manifest = ManifestFromRecordings(adopted);
  const fs::path scenario = dir / manifest.scenario_file;
  if (fs::exists(scenario)) {
    std::ifstream in(scenario);
    const std::string existing((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (existing != adopted.front().header.scenario_text()) {
      throw util::InputError::ForFile(scenario.string(), "exists and is not the scenario the recordings flew");
    }
  }
  {
    std::ofstream out(scenario);
    out << adopted.front().header.scenario_text();
    if (!out.flush()) throw std::runtime_error("cannot write " + scenario.string());
  }
  WriteManifest(dir.string(), manifest);
  return manifest;
}

}  // namespace skyshield::report
