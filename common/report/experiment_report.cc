#include "report/experiment_report.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>

#include "config/scenario_loader.h"
#include "dynamics/prediction_model.h"
#include "metrics/flight_trace.h"
#include "report/experiment_figures.h"
#include "report/experiment_manifest.h"
#include "report/experiment_page.h"
#include "report/price_of_honesty.h"
#include "report/summary_json.h"

namespace skyshield::report {

namespace {

namespace fs = std::filesystem;
using metrics::FlightAnalysis;
using metrics::FlightRun;
using metrics::ModeSummary;

/// The paper's figures for the same measure (§VI): 24.99 % restrictive, 63.1 % learned.
constexpr double kPaperRestrictive = 0.2499;
constexpr double kPaperLearned = 0.631;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// What the report works from: the run directory, its manifest and scenario, and the model w_k is measured with.
struct RunInputs {
  fs::path dir;
  ExperimentManifest manifest;
  config::Scenario scenario;
  dynamics::PredictionModel model;
  dynamics::Input u_hover;
};

/// The figures' part of summary.json and the files written, as the report goes.
struct Outputs {
  nlohmann::json figures = {{"heatmaps", nlohmann::json::object()}, {"flights", nlohmann::json::array()}};
  std::vector<std::string> files;

  void AddFigure(const std::string& stem) {
    files.push_back(stem + ".png");
    files.push_back(stem + ".svg");
  }
};

/// Loads and checks one flight's recording against the manifest; the reason if it is not usable.
std::string LoadFlight(const RunInputs& in, const FlightRun& run, const RecordingLoader& load, metrics::LoadedRecording& loaded,
                       metrics::FlightTrace& trace) {
  std::string problem;
  try {
    loaded = load((in.dir / run.recording).string(), in.scenario);
    if (loaded.mode != run.mode) {
      problem = std::string("the recording's header says mode ") + metrics::RecordedModeName(loaded.mode) + ", the manifest " +
                config::ShieldModeName(run.mode);
    }
    if (loaded.seed != run.seed) problem = "the recording's header says seed " + std::to_string(loaded.seed) + ", the manifest " + std::to_string(run.seed);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  if (problem.empty()) {
    trace = metrics::BuildFlightTrace(loaded.samples, in.model, in.u_hover);
    if (trace.steps.empty()) problem = "no valid state sample of drone '" + loaded.drone_id + "'";
  }
  return problem;
}

/// Analyses every flight of the manifest, one at a time (a full canyon flight is ~15,000 steps), and draws its
/// time series. Usable flights first (manifest order), then the others. `footprints` receives the footprint
/// centres of each mode's first usable flight.
/// The learned mode's usable flights are also re-decided under the price of honesty's rules (`price`, `seconds`
/// its wall time).
std::vector<ReportedFlight> AnalyzeFlights(const RunInputs& in, const RecordingLoader& load,
                                           std::map<config::ShieldMode, std::vector<Eigen::Vector2d>>& footprints,
                                           Outputs& out, PriceOfHonesty& price, double& seconds) {
  std::vector<ReportedFlight> usable, unusable;
  for (const FlightRun& run : in.manifest.flights) {
    metrics::LoadedRecording loaded;
    metrics::FlightTrace trace;
    ReportedFlight flight;
    flight.run = run;
    flight.problem = LoadFlight(in, run, load, loaded, trace);
    if (!flight.problem.empty()) {
      unusable.push_back(std::move(flight));
      continue;
    }
    flight.analysis = metrics::AnalyzeFlight(run, loaded.samples, trace, in.scenario);
    flight.recording = RecordingNotes{loaded.end, loaded.corrupt_records, loaded.undecodable, loaded.rejected};
    usable.push_back(std::move(flight));
    if (!footprints.count(run.mode)) footprints[run.mode] = FootprintCentres(trace, in.scenario, 0.1);
    const std::string mode = config::ShieldModeName(run.mode);
    const std::string stem = "figures/flight_" + mode + "_" + std::to_string(run.index + 1);
    DrawFlightTimeSeries(trace, run, in.scenario, (in.dir / stem).string());
    if (run.mode == config::ShieldMode::kLearned) {
      const auto start = std::chrono::steady_clock::now();
      price.AddFlight(trace);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    out.figures["flights"].push_back({{"mode", mode}, {"index", run.index}, {"seed", run.seed}, {"stem", stem}});
    out.AddFigure(stem);
  }
  if (usable.empty()) {
    throw std::runtime_error("no usable flight: " + (unusable.empty() ? std::string("none listed") : unusable[0].problem));
  }
  for (ReportedFlight& f : unusable) usable.push_back(std::move(f));
  return usable;
}

/// The per-mode measures (in ExperimentModes order, modes without a usable flight left out) and their heatmaps.
std::vector<ModeSummary> SummarizeModes(const RunInputs& in, const std::vector<const FlightAnalysis*>& all,
                                        std::map<config::ShieldMode, std::vector<Eigen::Vector2d>>& footprints, Outputs& out) {
  std::vector<ModeSummary> modes;
  for (const config::ShieldMode mode : ExperimentModes()) {
    std::vector<const FlightAnalysis*> of_mode;
    for (const FlightAnalysis* a : all) {
      if (a->run.mode == mode) of_mode.push_back(a);
    }
    if (of_mode.empty()) continue;
    modes.push_back(metrics::SummarizeMode(mode, of_mode, metrics::EvaluationRegionOf(in.scenario),
                                           in.scenario.DluConfigFor(mode).bound_rule));
    const std::string stem = std::string("figures/safe_ratio_") + config::ShieldModeName(mode);
    DrawSafeRatioHeatmap(modes.back(), in.scenario, footprints[mode], (in.dir / stem).string());
    out.figures["heatmaps"][config::ShieldModeName(mode)] = stem;
    out.AddFigure(stem);
  }
  return modes;
}

nlohmann::json ReportedFlightToJson(const ReportedFlight& f) {
  if (!f.usable()) {
    return {{"mode", config::ShieldModeName(f.run.mode)}, {"index", f.run.index}, {"seed", f.run.seed},
            {"recording", f.run.recording}, {"usable", false}, {"problem", f.problem}};
  }
  nlohmann::json j = FlightAnalysisToJson(*f.analysis);
  j.update({{"usable", true},
            {"recording_end", f.recording.end},
            {"corrupt_records", f.recording.corrupt_records},
            {"undecodable_samples", f.recording.undecodable_samples},
            {"rejected_samples", f.recording.rejected_samples}});
  return j;
}

/// The paper's canyon safe ratios and ours, learned over restrictive and learned over fixed box (what learning
/// buys at the fixed box's stated verdict validity), and every mode's ratio over restrictive and over fixed box
/// ("over_restrictive", "over_fixed_box", keyed by mode); null if a ratio is missing or the denominator is 0.
nlohmann::json ComparisonToJson(const std::vector<ModeSummary>& modes) {
  std::map<config::ShieldMode, double> canyon;
  for (const ModeSummary& m : modes) canyon[m.mode] = m.canyon.mean_ratio;
  nlohmann::json comparison = {{"paper_canyon_safe_ratio", {{"restrictive", kPaperRestrictive}, {"learned", kPaperLearned}}},
                               {"paper_learned_over_restrictive", kPaperLearned / kPaperRestrictive}};
  const auto ratio = [&canyon](config::ShieldMode numerator, config::ShieldMode denominator) -> nlohmann::json {
    const auto n = canyon.find(numerator);
    const auto d = canyon.find(denominator);
    if (n == canyon.end() || d == canyon.end() || !std::isfinite(n->second) || !std::isfinite(d->second) || d->second <= 0.0) {
      return nullptr;
    }
    return n->second / d->second;
  };
  comparison["learned_over_restrictive"] = ratio(config::ShieldMode::kLearned, config::ShieldMode::kRestrictive);
  comparison["learned_over_fixed_box"] = ratio(config::ShieldMode::kLearned, config::ShieldMode::kFixedBox);
  nlohmann::json over_restrictive = nlohmann::json::object(), over_fixed_box = nlohmann::json::object();
  for (const ModeSummary& m : modes) {
    if (m.mode != config::ShieldMode::kRestrictive) over_restrictive[config::ShieldModeName(m.mode)] = ratio(m.mode, config::ShieldMode::kRestrictive);
    if (m.mode != config::ShieldMode::kFixedBox) over_fixed_box[config::ShieldModeName(m.mode)] = ratio(m.mode, config::ShieldMode::kFixedBox);
  }
  comparison["over_restrictive"] = over_restrictive;
  comparison["over_fixed_box"] = over_fixed_box;
  return comparison;
}

nlohmann::json SummaryToJson(const RunInputs& in, const ExperimentReport& report, const nlohmann::json& figures,
                             const nlohmann::json& price_of_honesty) {
  nlohmann::json modes = nlohmann::json::object(), seeds = nlohmann::json::object();
  for (const ModeSummary& m : report.modes) {
    modes[config::ShieldModeName(m.mode)] = ModeSummaryToJson(m);
    seeds[config::ShieldModeName(m.mode)] = m.seeds;
  }
  nlohmann::json flights = nlohmann::json::array();
  for (const ReportedFlight& f : report.flights) flights.push_back(ReportedFlightToJson(f));
  const metrics::XyRegion region = metrics::EvaluationRegionOf(in.scenario);
  return {{"format_version", 1},
          {"scenario", in.scenario.name},
          {"scenario_file", in.manifest.scenario_file},
          {"created_utc", in.manifest.created_utc},
          {"stack", "dds"},
          {"timing", in.manifest.timing},
          {"grid_cell_m", 0.02},
          {"evaluation_region",
           {{"x_min_m", region.x_min}, {"x_max_m", region.x_max}, {"y_min_m", region.y_min}, {"y_max_m", region.y_max}}},
          {"seeds", seeds},
          {"modes", modes},
          {"comparison", ComparisonToJson(report.modes)},
          {"price_of_honesty", price_of_honesty},
          {"price_of_honesty_source", {{"mode", config::ShieldModeName(config::ShieldMode::kLearned)}, {"flights", report.price_of_honesty_flights}}},
          {"flights", flights},
          {"figures", figures}};
}

}  // namespace

ExperimentReport WriteExperimentReport(const std::string& run_dir, const RecordingLoader& load) {
  const fs::path dir(run_dir);
  ExperimentManifest manifest = ReadManifest(run_dir);
  config::Scenario scenario = config::LoadScenarioFile((dir / manifest.scenario_file).string());
  const dynamics::PredictionModel model(scenario.prediction_model, scenario.quadrotor, scenario.control_period_s);
  const dynamics::Input u_hover = scenario.quadrotor.HoverInput();
  const RunInputs in{dir, std::move(manifest), std::move(scenario), model, u_hover};
  fs::create_directories(dir / "figures");

  ExperimentReport report;
  Outputs out;
  std::map<config::ShieldMode, std::vector<Eigen::Vector2d>> footprints;  // of each mode's first flight
  PriceOfHonesty price(in.scenario, in.model, DefaultHonestyRules());
  report.flights = AnalyzeFlights(in, load, footprints, out, price, report.price_of_honesty_seconds);
  report.price_of_honesty_flights = price.flights();
  std::vector<const FlightAnalysis*> all;
  for (const ReportedFlight& f : report.flights) {
    if (f.usable()) all.push_back(&*f.analysis);
  }
  report.modes = SummarizeModes(in, all, footprints, out);
  DrawTrainingFigure(all, (dir / "figures/training").string());
  out.figures["training"] = "figures/training";
  out.AddFigure("figures/training");

  const metrics::XyRegion region = metrics::EvaluationRegionOf(in.scenario);
  const nlohmann::json price_json = price.flights() > 0 ? PriceOfHonestyToJson(price, region) : nlohmann::json::array();
  if (price.flights() > 0) {
    DrawPriceOfHonestyFigure(price_json, report.modes, (dir / "figures/price_of_honesty").string());
    out.figures["price_of_honesty"] = "figures/price_of_honesty";
    out.AddFigure("figures/price_of_honesty");
  }
  report.summary = SummaryToJson(in, report, out.figures, price_json);
  report.files = std::move(out.files);
  WriteText(dir / "summary.json", report.summary.dump(2) + "\n");
  report.files.push_back("summary.json");
  WriteText(dir / "index.html", RenderExperimentPage(report.summary));
  report.files.push_back("index.html");
  return report;
}

std::vector<std::string> IncompleteFlights(const ExperimentReport& report) {
  std::vector<std::string> problems;
  for (const ReportedFlight& f : report.flights) {
    if (!f.usable()) {
      problems.push_back(f.run.recording + " not usable: " + f.problem);
    } else if (f.recording.end != "clean" || f.recording.corrupt_records > 0) {
      problems.push_back(f.run.recording + ": recording " + f.recording.end + ", " +
                         std::to_string(f.recording.corrupt_records) + " corrupt records");
    }
  }
  return problems;
}

}  // namespace skyshield::report
