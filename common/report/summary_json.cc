#include "report/summary_json.h"

#include <algorithm>

#include "config/scenario.h"
#include "report/number_format.h"

namespace skyshield::report {

nlohmann::json FlightMetricsToJson(const metrics::FlightMetrics& m) {
  return {{"steps", m.steps},
          {"completed", m.completed},
          {"collided", m.collided},
          {"min_clearance_m", m.min_clearance_m},
          {"duration_s", m.duration_s},
          {"tracking_error_m", m.tracking_error_m},
          {"commands", m.commands},
          {"safe", m.safe},
          {"replaced", m.replaced},
          {"failsafe_steps", m.failsafe_steps},
          {"learned_bounds_steps", m.learned_bounds},
          {"safe_share", m.commands > 0 ? static_cast<double>(m.safe) / static_cast<double>(m.commands) : 0.0},
          {"verify_time_us_p50", m.verify_time_us_p50},
          {"verify_time_us_p99", m.verify_time_us_p99},
          {"loop_latency_ms_p50", m.loop_latency_ms_p50},
          {"loop_latency_ms_p99", m.loop_latency_ms_p99},
          {"gateway_round_trip_ms_p50", m.gateway_round_trip_ms_p50},
          {"gateway_round_trip_ms_p99", m.gateway_round_trip_ms_p99}};
}

nlohmann::json CoverageToJson(const learning::CoverageCounts& c) {
  nlohmann::json per_component = nlohmann::json::array();
  for (int i = 0; i < learning::kStateSize; ++i) per_component.push_back(NumberOrNull(c.Share(i)));
  return {{"steps", c.steps}, {"all_components", NumberOrNull(c.Share())}, {"per_component", per_component}};
}

nlohmann::json EstimateAccuracyToJson(const metrics::EstimateAccuracy& a) {
  const auto vec = [](const Eigen::Vector3d& v) {
    nlohmann::json out = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) out.push_back(NumberOrNull(v(i)));
    return out;
  };
  const bool any = a.steps > 0;
  return {{"steps", a.steps},
          {"velocity_error_rms_mps", vec(a.VelocityErrorRms())},
          {"velocity_error_max_mps", any ? vec(a.velocity_error_max_mps) : nlohmann::json(nullptr)},
          {"position_error_rms_m", vec(a.PositionErrorRms())},
          {"position_error_max_m", any ? vec(a.position_error_max_m) : nlohmann::json(nullptr)},
          {"outside_footprint_margin_share", NumberOrNull(a.OutsideBoundShare())}};
}

nlohmann::json ValidityToJson(const learning::ValidityCounts& c) {
  nlohmann::json missed = nlohmann::json::array();
  for (int i = 0; i < learning::kStateSize; ++i) {
    missed.push_back(c.decided() > 0 ? nlohmann::json(static_cast<double>(c.missed[i]) / static_cast<double>(c.decided()))
                                     : nlohmann::json(nullptr));
  }
  // The values of one window (6 N), as counted: the implied rate is the per-value miss rate that would give
  // this validity with independent values.
  const int values_per_window = c.decided() > 0 ? static_cast<int>(c.values_checked / c.decided()) : 0;
  return {{"validity", NumberOrNull(c.Validity())},
          {"safe_verdicts", c.verdicts},
          {"valid", c.valid},
          {"invalid", c.invalid},
          {"undecidable", c.undecidable()},
          {"undecidable_share", NumberOrNull(c.UndecidableShare())},
          {"undecidable_reasons",
           {{"end_of_flight", c.undecidable_end},
            {"missing_state", c.undecidable_missing},
            {"ground_contact", c.undecidable_ground},
            {"unknown_box", c.undecidable_unknown_box}}},
          {"missed_per_component", missed},
          {"per_value_miss_rate", NumberOrNull(c.PerValueMissRate())},
          {"implied_per_value_miss_rate",
           values_per_window > 0 ? NumberOrNull(learning::ImpliedPerValueMissRate(c.Validity(), values_per_window))
                                 : nlohmann::json(nullptr)}};
}

nlohmann::json RegionValidityToJson(const metrics::RegionValidity& v) {
  return {{"whole_flight", ValidityToJson(v.whole_flight)},
          {"open_space", ValidityToJson(v.open_space)},
          {"narrow_part", ValidityToJson(v.narrow_part)}};
}

nlohmann::json RegionRatioToJson(const metrics::SafeRatioGrid::RegionRatio& r) {
  return {{"mean_cell_safe_ratio", NumberOrNull(r.mean_ratio)},
          {"nonempty_cells", r.nonempty_cells},
          {"verdicts", r.verdicts},
          {"safe_verdicts", r.safe}};
}

nlohmann::json ModeSummaryToJson(const metrics::ModeSummary& s) {
  return {{"bound_rule", s.bound_rule ? nlohmann::json(learning::BoundRuleName(*s.bound_rule)) : nlohmann::json(nullptr)},
          {"canyon_safe_ratio", NumberOrNull(s.canyon.mean_ratio)},
          {"canyon", RegionRatioToJson(s.canyon)},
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
          {"state_estimate", EstimateAccuracyToJson(s.estimate)},
          {"verdict_validity", NumberOrNull(s.validity.whole_flight.Validity())},
          {"verdict_validity_detail", RegionValidityToJson(s.validity)},
          {"learned_box_validity", RegionValidityToJson(s.learned_box_validity)},
          {"tracking_error_m", NumberOrNull(s.tracking_error_m)},
          {"min_clearance_m", NumberOrNull(s.min_clearance_m)},
          {"verify_time_us_p50", s.verify_time_us_p50},
          {"verify_time_us_p99", s.verify_time_us_p99},
          {"loop_latency_ms_p50", s.loop_latency_ms_p50},
          {"loop_latency_ms_p99", s.loop_latency_ms_p99}};
}

nlohmann::json FlightAnalysisToJson(const metrics::FlightAnalysis& f) {
  nlohmann::json j = FlightMetricsToJson(f.metrics);
  j["mode"] = config::ShieldModeName(f.run.mode);
  j["index"] = f.run.index;
  j["seed"] = f.run.seed;
  j["recording"] = f.run.recording;
  j["canyon_safe_ratio"] = NumberOrNull(f.canyon.mean_ratio);
  j["canyon"] = RegionRatioToJson(f.canyon);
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
  j["state_estimate"] = EstimateAccuracyToJson(f.estimate);
  j["verdict_validity"] = NumberOrNull(f.validity.whole_flight.Validity());
  j["verdict_validity_detail"] = RegionValidityToJson(f.validity);
  return j;
}

const std::vector<std::string>& MachineDependentSummaryKeys() {
  static const std::vector<std::string> keys = {"verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p50",
                                                "loop_latency_ms_p99", "gateway_round_trip_ms_p50",
                                                "gateway_round_trip_ms_p99"};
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

}  // namespace skyshield::report
