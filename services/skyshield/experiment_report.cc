#include "experiment_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "config/scenario_loader.h"
#include "dynamics/linear_model.h"
#include "experiment_figures.h"
#include "experiment_manifest.h"
#include "experiment_page.h"

namespace skyshield::cli {

namespace {

namespace fs = std::filesystem;

/// The paper's figures for the same measure (§VI): 24.99 % restrictive, 63.1 % learned.
constexpr double kPaperRestrictive = 0.2499;
constexpr double kPaperLearned = 0.631;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

const std::vector<std::string>& MachineDependentSummaryKeys() {
  static const std::vector<std::string> keys = {"verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p50",
                                                "loop_latency_ms_p99"};
  return keys;
}

nlohmann::json WithoutMachineDependentKeys(const nlohmann::json& summary) {
  if (summary.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : summary) out.push_back(WithoutMachineDependentKeys(item));
    return out;
  }
  if (!summary.is_object()) return summary;
  nlohmann::json out = nlohmann::json::object();
  const auto& keys = MachineDependentSummaryKeys();
  for (const auto& [key, value] : summary.items()) {
    if (key == "created_utc" || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    out[key] = WithoutMachineDependentKeys(value);
  }
  return out;
}

ExperimentReport WriteExperimentReport(const std::string& run_dir, const RecordingLoader& load) {
  const fs::path dir(run_dir);
  const ExperimentManifest manifest = ReadManifest(run_dir);
  const config::Scenario scenario = config::LoadScenarioFile((dir / manifest.scenario_file).string());
  const dynamics::DiscreteLinearModel model = dynamics::DiscretizeHoverModel(scenario.quadrotor, scenario.control_period_s);
  const dynamics::Input u_hover = scenario.quadrotor.HoverInput();
  fs::create_directories(dir / "figures");

  ExperimentReport report;
  nlohmann::json figures = {{"heatmaps", nlohmann::json::object()}, {"flights", nlohmann::json::array()}};
  std::vector<std::unique_ptr<FlightAnalysis>> analyses;
  std::map<std::string, std::vector<Eigen::Vector2d>> footprints;  // of each mode's first flight
  std::vector<nlohmann::json> recording_notes;                      // per usable flight: what the loader dropped
  nlohmann::json unusable = nlohmann::json::array();
  for (const FlightRun& run : manifest.flights) {
    LoadedRecording loaded;
    std::string problem;
    try {
      loaded = load((dir / run.recording).string(), scenario);
      if (loaded.mode != run.mode) problem = "the recording's header says mode " + loaded.mode + ", the manifest " + run.mode;
      if (loaded.seed != run.seed) problem = "the recording's header says seed " + std::to_string(loaded.seed) + ", the manifest " + std::to_string(run.seed);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    FlightTrace trace;
    if (problem.empty()) {
      trace = BuildFlightTrace(loaded.samples, model, u_hover);
      if (trace.steps.empty()) problem = "no valid state sample of drone '" + loaded.drone_id + "'";
    }
    if (!problem.empty()) {
      unusable.push_back({{"mode", run.mode}, {"index", run.index}, {"seed", run.seed}, {"recording", run.recording},
                          {"usable", false}, {"problem", problem}});
      continue;
    }
    analyses.push_back(std::make_unique<FlightAnalysis>(AnalyzeFlight(run, loaded.samples, trace, scenario)));
    recording_notes.push_back({{"usable", true},
                               {"recording_end", loaded.end},
                               {"corrupt_records", loaded.corrupt_records},
                               {"undecodable_samples", loaded.undecodable},
                               {"rejected_samples", loaded.rejected}});
    if (!footprints.count(run.mode)) footprints[run.mode] = FootprintCentres(trace, scenario, 0.1);
    const std::string stem = "figures/flight_" + run.mode + "_" + std::to_string(run.index + 1);
    DrawFlightTimeSeries(trace, run, scenario, (dir / stem).string());
    figures["flights"].push_back({{"mode", run.mode}, {"index", run.index}, {"seed", run.seed}, {"stem", stem}});
    report.files.push_back(stem + ".png");
    report.files.push_back(stem + ".svg");
  }
  if (analyses.empty()) {
    throw std::runtime_error("no usable flight: " + (unusable.empty() ? std::string("none listed") : unusable[0]["problem"].get<std::string>()));
  }

  nlohmann::json modes = nlohmann::json::object(), seeds = nlohmann::json::object();
  std::map<std::string, double> canyon;
  std::vector<const FlightAnalysis*> all;
  for (const auto& a : analyses) all.push_back(a.get());
  for (const std::string& mode : ExperimentModes()) {
    std::vector<const FlightAnalysis*> of_mode;
    for (const FlightAnalysis* a : all) {
      if (a->run.mode == mode) of_mode.push_back(a);
    }
    if (of_mode.empty()) continue;
    const ModeSummary summary = SummarizeMode(mode, of_mode, EvaluationRegionOf(scenario));
    modes[mode] = ModeSummaryToJson(summary);
    seeds[mode] = summary.seeds;
    canyon[mode] = summary.canyon.mean_ratio;
    const std::string stem = "figures/safe_ratio_" + mode;
    DrawSafeRatioHeatmap(summary, scenario, footprints[mode], (dir / stem).string());
    figures["heatmaps"][mode] = stem;
    report.files.push_back(stem + ".png");
    report.files.push_back(stem + ".svg");
  }
  DrawTrainingFigure(all, (dir / "figures/training").string());
  figures["training"] = "figures/training";
  report.files.push_back("figures/training.png");
  report.files.push_back("figures/training.svg");

  nlohmann::json flights = nlohmann::json::array();
  for (size_t i = 0; i < all.size(); ++i) {
    flights.push_back(FlightAnalysisToJson(*all[i]));
    flights.back().update(recording_notes[i]);
  }
  for (const nlohmann::json& f : unusable) flights.push_back(f);
  nlohmann::json comparison = {{"paper_canyon_safe_ratio", {{"restrictive", kPaperRestrictive}, {"learned", kPaperLearned}}},
                               {"paper_learned_over_restrictive", kPaperLearned / kPaperRestrictive}};
  if (canyon.count("restrictive") && canyon.count("learned") && std::isfinite(canyon["learned"]) &&
      std::isfinite(canyon["restrictive"]) && canyon["restrictive"] > 0.0) {
    comparison["learned_over_restrictive"] = canyon["learned"] / canyon["restrictive"];
  } else {
    comparison["learned_over_restrictive"] = nullptr;  // undefined: a ratio is missing or the restrictive one is 0
  }
  report.summary = {{"format_version", 1},
                    {"scenario", scenario.name},
                    {"scenario_file", manifest.scenario_file},
                    {"created_utc", manifest.created_utc},
                    {"stack", "dds"},
                    {"timing", manifest.timing},
                    {"grid_cell_m", 0.02},
                    {"evaluation_region",
                     {{"x_min_m", EvaluationRegionOf(scenario).x_min},
                      {"x_max_m", EvaluationRegionOf(scenario).x_max},
                      {"y_min_m", EvaluationRegionOf(scenario).y_min},
                      {"y_max_m", EvaluationRegionOf(scenario).y_max}}},
                    {"seeds", seeds},
                    {"modes", modes},
                    {"comparison", comparison},
                    {"flights", flights},
                    {"figures", figures}};
  WriteText(dir / "summary.json", report.summary.dump(2) + "\n");
  report.files.push_back("summary.json");
  WriteText(dir / "index.html", RenderExperimentPage(report.summary));
  report.files.push_back("index.html");
  return report;
}

}  // namespace skyshield::cli
