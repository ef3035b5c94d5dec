// summary.json's objects from the typed measures: every key of a mode's object with its value (non-finite
// measures as null, as summary.json has always written them), a flight's object, and the machine-dependent keys.
#include "report/summary_json.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "metrics/flight_trace.h"
#include "synthetic_flight.h"

namespace skyshield::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

metrics::ModeSummary AModeSummary() {
  metrics::ModeSummary s;
  s.mode = config::ShieldMode::kLearned;
  s.bound_rule = learning::BoundRule::kPaperK3;
  s.seeds = {1, 2};
  s.flights = 2;
  s.completed = 1;
  s.collisions = 1;
  s.canyon = {0.25, 4, 40, 10};
  s.safe_share = 0.5;
  s.verdicts = 80;
  s.training_steps = 7;
  s.skipped_training_steps = 3;
  s.coverage.steps = 4;
  s.coverage.inside_all = 2;
  for (int i = 0; i < learning::kStateSize; ++i) s.coverage.inside[i] = 4;
  s.validity.whole_flight.verdicts = 5;
  s.validity.whole_flight.valid = 3;
  s.validity.whole_flight.invalid = 1;
  s.validity.whole_flight.undecidable_end = 1;
  s.validity.whole_flight.missed[4] = 1;
  s.validity.whole_flight.values_checked = 4 * 60;
  s.validity.whole_flight.values_outside = 2;
  s.tracking_error_m = kNaN;  // no flight tracked a step
  s.min_clearance_m = 0.125;
  s.verify_time_us_p50 = 10.0;
  s.verify_time_us_p99 = 20.0;
  s.loop_latency_ms_p50 = 1.5;
  s.loop_latency_ms_p99 = 2.5;
  return s;
}

TEST(SummaryJsonTest, ModeSummaryHasEveryKeyOfSummaryJson) {
  const nlohmann::json none = nullptr;
  const nlohmann::json empty_coverage = {
      {"steps", 0}, {"all_components", none}, {"per_component", {none, none, none, none, none, none}}};
  const nlohmann::json empty_validity = {
      {"validity", none},
      {"safe_verdicts", 0},
      {"valid", 0},
      {"invalid", 0},
      {"undecidable", 0},
      {"undecidable_share", none},
      {"undecidable_reasons", {{"end_of_flight", 0}, {"missing_state", 0}, {"ground_contact", 0}, {"unknown_box", 0}}},
      {"missed_per_component", {none, none, none, none, none, none}},
      {"per_value_miss_rate", none},
      {"implied_per_value_miss_rate", none}};
  const nlohmann::json expected = {
      {"bound_rule", "PAPER_K3"},
      {"canyon_safe_ratio", 0.25},
      {"canyon", {{"mean_cell_safe_ratio", 0.25}, {"nonempty_cells", 4}, {"verdicts", 40}, {"safe_verdicts", 10}}},
      {"flights", 2},
      {"completed", 1},
      {"collisions", 1},
      {"seeds", {1, 2}},
      {"safe_share", 0.5},
      {"verdicts", 80},
      {"training_steps", 7},
      {"skipped_training_steps", 3},
      {"coverage", 0.5},
      {"coverage_detail", {{"steps", 4}, {"all_components", 0.5}, {"per_component", {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}}}},
      {"learned_coverage", empty_coverage},
      {"worst_case_coverage", empty_coverage},
      {"state_estimate",
       {{"steps", 0},
        {"velocity_error_rms_mps", {none, none, none}},
        {"velocity_error_max_mps", none},
        {"position_error_rms_m", {none, none, none}},
        {"position_error_max_m", none},
        {"outside_footprint_margin_share", none}}},
      {"verdict_validity", 0.75},
      {"verdict_validity_detail",
       {{"whole_flight",
         {{"validity", 0.75},
          {"safe_verdicts", 5},
          {"valid", 3},
          {"invalid", 1},
          {"undecidable", 1},
          {"undecidable_share", 0.2},
          {"undecidable_reasons", {{"end_of_flight", 1}, {"missing_state", 0}, {"ground_contact", 0}, {"unknown_box", 0}}},
          {"missed_per_component", {0.0, 0.0, 0.0, 0.0, 0.25, 0.0}},
          {"per_value_miss_rate", 2.0 / 240.0},
          {"implied_per_value_miss_rate", 1.0 - std::pow(0.75, 1.0 / 60.0)}}},
        {"open_space", empty_validity},
        {"narrow_part", empty_validity}}},
      {"learned_box_validity",
       {{"whole_flight", empty_validity}, {"open_space", empty_validity}, {"narrow_part", empty_validity}}},
      {"tracking_error_m", none},
      {"min_clearance_m", 0.125},
      {"verify_time_us_p50", 10.0},
      {"verify_time_us_p99", 20.0},
      {"loop_latency_ms_p50", 1.5},
      {"loop_latency_ms_p99", 2.5}};
  EXPECT_EQ(ModeSummaryToJson(AModeSummary()), expected);
}

TEST(SummaryJsonTest, AModeWithoutVerdictsInTheRegionIsNull) {
  metrics::ModeSummary s = AModeSummary();
  s.canyon.mean_ratio = kNaN;
  s.safe_share = kNaN;
  const nlohmann::json j = ModeSummaryToJson(s);
  EXPECT_TRUE(j["canyon_safe_ratio"].is_null());
  EXPECT_TRUE(j["canyon"]["mean_cell_safe_ratio"].is_null());
  EXPECT_TRUE(j["safe_share"].is_null());
}

TEST(SummaryJsonTest, FlightAnalysisCarriesTheRunAndTheFlightMetrics) {
  const config::Scenario scenario = testing::SmallCanyon();
  const auto samples = testing::MakeSyntheticFlight(testing::SyntheticFlightSpec{}, scenario);
  const metrics::FlightTrace trace = metrics::BuildFlightTrace(
      samples, dynamics::PredictionModel(scenario.prediction_model, scenario.quadrotor, scenario.control_period_s), scenario.quadrotor.HoverInput());
  const metrics::FlightAnalysis a = metrics::AnalyzeFlight(
      metrics::FlightRun{config::ShieldMode::kRestrictive, 2, 9, "recordings/restrictive-3.skyrec"}, samples, trace, scenario);
  const nlohmann::json j = FlightAnalysisToJson(a);
  EXPECT_EQ(j["mode"], "restrictive");
  EXPECT_EQ(j["index"], 2);
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["recording"], "recordings/restrictive-3.skyrec");
  EXPECT_EQ(j["verdicts"], a.verdicts);
  EXPECT_EQ(j["steps"], a.metrics.steps);
  // Every key of the per-flight metrics is in the flight's object.
  const nlohmann::json metrics = FlightMetricsToJson(a.metrics);
  for (auto it = metrics.begin(); it != metrics.end(); ++it) EXPECT_TRUE(j.contains(it.key())) << it.key();
}

TEST(SummaryJsonTest, MachineDependentKeysAreTheTimings) {
  EXPECT_EQ(MachineDependentSummaryKeys(),
            (std::vector<std::string>{"verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p50", "loop_latency_ms_p99",
                                      "gateway_round_trip_ms_p50", "gateway_round_trip_ms_p99"}));
}

}  // namespace
}  // namespace skyshield::report
