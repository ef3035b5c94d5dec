#include "experiment_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mission/flight_plan.h"
#include "util/latency_stats.h"

namespace skyshield::cli {

namespace {

nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

nlohmann::json CoverageToJson(const learning::CoverageCounts& c) {
  nlohmann::json per_component = nlohmann::json::array();
  for (int i = 0; i < learning::kStateSize; ++i) per_component.push_back(NumberOrNull(c.Share(i)));
  return {{"steps", c.steps}, {"all_components", NumberOrNull(c.Share())}, {"per_component", per_component}};
}

nlohmann::json RegionToJson(const SafeRatioGrid::RegionRatio& r) {
  return {{"mean_cell_safe_ratio", NumberOrNull(r.mean_ratio)},
          {"nonempty_cells", r.nonempty_cells},
          {"verdicts", r.verdicts},
          {"safe_verdicts", r.safe}};
}

void Merge(learning::CoverageCounts& into, const learning::CoverageCounts& from) {
  into.steps += from.steps;
  into.inside_all += from.inside_all;
  for (int i = 0; i < learning::kStateSize; ++i) into.inside[i] += from.inside[i];
}

}  // namespace

XyRegion EvaluationRegionOf(const config::Scenario& scenario) {
  const sim::CanyonRegions& r = scenario.sim.world.regions();
  return XyRegion{r.evaluation_x_min_m, r.evaluation_x_max_m, r.evaluation_y_min_m, r.evaluation_y_max_m};
}

FlightAnalysis AnalyzeFlight(const FlightRun& run, const std::vector<TimedSample>& samples, const FlightTrace& trace,
                             const config::Scenario& scenario) {
  FlightAnalysis a;
  a.run = run;
  FlightTimings timings;
  a.metrics = ComputeFlightMetrics(samples, mission::FlightPlan(scenario.flight_plan).plan_length(), &timings);
  a.verify_time_us = std::move(timings.verify_time_us);
  a.loop_latency_ms = std::move(timings.loop_latency_ms);
  const sim::DisturbanceEnvelope& envelope = scenario.worst_case_envelope;
  uint64_t last_version = 0;
  for (const FlightStep& step : trace.steps) {
    // A verdict counts once a later state followed it, as in ComputeFlightMetrics: the last state's command is
    // never applied, and whether it was recorded depends on timing.
    const bool followed = step.seq < trace.steps.back().seq;
    if (followed && step.command && step.command->proposal_received && a.grid.Add(step.x(0), step.x(1), step.command->safe)) {
      ++a.verdicts;
      a.safe_verdicts += step.command->safe ? 1 : 0;
    }
    if (step.w && step.bounds) {
      a.coverage.Add(*step.w, step.bounds->lower, step.bounds->upper);
      if (step.bounds->kind == loop::BoundsKind::kLearned) a.learned_coverage.Add(*step.w, step.bounds->lower, step.bounds->upper);
    }
    if (step.w) a.worst_case_coverage.Add(*step.w, envelope.lower, envelope.upper);
    if (step.proposal && followed) {  // the same rule: the last state's proposal may or may not be recorded
      a.training_steps = static_cast<int64_t>(step.proposal->policy_version);
      a.skipped_training_steps = static_cast<int64_t>(step.proposal->skipped_training_steps);
      a.training_steps_over_time.t_s.push_back(step.sim_time_s);
      a.training_steps_over_time.value.push_back(static_cast<double>(step.proposal->policy_version));
      // A proposal after a training step carries that step's loss: one point per training step.
      if (step.proposal->policy_version > last_version) {
        a.training_loss.t_s.push_back(step.sim_time_s);
        a.training_loss.value.push_back(step.proposal->training_loss);
        last_version = step.proposal->policy_version;
      }
    }
  }
  a.canyon = a.grid.InRegion(EvaluationRegionOf(scenario));
  return a;
}

ModeSummary SummarizeMode(const std::string& mode, const std::vector<const FlightAnalysis*>& flights, const XyRegion& region) {
  if (flights.empty()) throw std::invalid_argument("SummarizeMode: no flights for mode '" + mode + "'");
  ModeSummary s;
  s.mode = mode;
  s.min_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<double> verify, latency;
  int64_t safe = 0;
  double tracking = 0.0;
  int tracking_flights = 0;
  for (const FlightAnalysis* f : flights) {
    if (f->run.mode != mode) {
      throw std::invalid_argument("SummarizeMode: flight " + std::to_string(f->run.index) + " is of mode '" + f->run.mode +
                                  "', not '" + mode + "'");
    }
    s.seeds.push_back(f->run.seed);
    ++s.flights;
    s.completed += f->metrics.completed ? 1 : 0;
    s.collisions += f->metrics.collided ? 1 : 0;
    s.grid.Merge(f->grid);
    for (const auto& [index, cell] : f->grid.cells()) {
      safe += cell.safe;
      s.verdicts += cell.total;
    }
    s.training_steps += f->training_steps;
    s.skipped_training_steps += f->skipped_training_steps;
    Merge(s.coverage, f->coverage);
    Merge(s.learned_coverage, f->learned_coverage);
    Merge(s.worst_case_coverage, f->worst_case_coverage);
    if (f->metrics.tracked_steps > 0) {
      tracking += f->metrics.tracking_error_m;
      ++tracking_flights;
    }
    if (f->metrics.truth_samples > 0) s.min_clearance_m = std::min(s.min_clearance_m, f->metrics.min_clearance_m);
    verify.insert(verify.end(), f->verify_time_us.begin(), f->verify_time_us.end());
    latency.insert(latency.end(), f->loop_latency_ms.begin(), f->loop_latency_ms.end());
  }
  s.canyon = s.grid.InRegion(region);
  s.safe_share = s.verdicts > 0 ? static_cast<double>(safe) / static_cast<double>(s.verdicts) : std::numeric_limits<double>::quiet_NaN();
  s.tracking_error_m = tracking_flights > 0 ? tracking / tracking_flights : std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(s.min_clearance_m)) s.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  s.verify_time_us_p50 = util::NearestRankPercentile(verify, 50);
  s.verify_time_us_p99 = util::NearestRankPercentile(verify, 99);
  s.loop_latency_ms_p50 = util::NearestRankPercentile(latency, 50);
  s.loop_latency_ms_p99 = util::NearestRankPercentile(latency, 99);
  return s;
}

nlohmann::json ModeSummaryToJson(const ModeSummary& s) {
  return {{"canyon_safe_ratio", NumberOrNull(s.canyon.mean_ratio)},
          {"canyon", RegionToJson(s.canyon)},
          {"flights", s.flights},
          {"completed", s.completed},
          {"collisions", s.collisions},
          {"seeds", s.seeds},
          {"safe_share", NumberOrNull(s.safe_share)},
          {"verdicts", s.verdicts},
          {"training_steps", s.training_steps},
          {"skipped_training_steps", s.skipped_training_steps},
          {"coverage", NumberOrNull(s.coverage.Share())},
          {"coverage_detail", CoverageToJson(s.coverage)},
          {"learned_coverage", CoverageToJson(s.learned_coverage)},
          {"worst_case_coverage", CoverageToJson(s.worst_case_coverage)},
          {"tracking_error_m", NumberOrNull(s.tracking_error_m)},
          {"min_clearance_m", NumberOrNull(s.min_clearance_m)},
          {"verify_time_us_p50", s.verify_time_us_p50},
          {"verify_time_us_p99", s.verify_time_us_p99},
          {"loop_latency_ms_p50", s.loop_latency_ms_p50},
          {"loop_latency_ms_p99", s.loop_latency_ms_p99}};
}

nlohmann::json FlightAnalysisToJson(const FlightAnalysis& f) {
  nlohmann::json j = FlightMetricsToJson(f.metrics);
  j["mode"] = f.run.mode;
  j["index"] = f.run.index;
  j["seed"] = f.run.seed;
  j["recording"] = f.run.recording;
  j["canyon_safe_ratio"] = NumberOrNull(f.canyon.mean_ratio);
  j["canyon"] = RegionToJson(f.canyon);
  j["verdicts"] = f.verdicts;
  // Verdicts on proposals, as the mode's safe_share (the flight summary's counts every command).
  j["safe_share"] = f.verdicts > 0 ? nlohmann::json(static_cast<double>(f.safe_verdicts) / static_cast<double>(f.verdicts))
                                   : nlohmann::json(nullptr);
  if (f.metrics.truth_samples == 0) j["min_clearance_m"] = nullptr;
  if (f.metrics.tracked_steps == 0) j["tracking_error_m"] = nullptr;
  j["training_steps"] = f.training_steps;
  j["skipped_training_steps"] = f.skipped_training_steps;
  j["coverage"] = NumberOrNull(f.coverage.Share());
  j["learned_coverage"] = NumberOrNull(f.learned_coverage.Share());
  j["worst_case_coverage"] = NumberOrNull(f.worst_case_coverage.Share());
  return j;
}

}  // namespace skyshield::cli
