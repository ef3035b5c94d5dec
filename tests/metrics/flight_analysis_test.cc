// The per-flight and per-mode measures on small synthetic flights with hand-computed values, and the step table
// they are computed from (BuildFlightTrace: alignment, the disturbance w_k of paper §III-B, missing samples).
#include "dynamics/prediction_model.h"
#include "metrics/flight_analysis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "dynamics/linear_model.h"
#include "metrics/flight_metrics.h"
#include "metrics/mode_summary.h"
#include "report/summary_json.h"
#include "synthetic_flight.h"

namespace skyshield::metrics {
namespace {

using testing::MakeSyntheticFlight;
using testing::SmallCanyon;
using testing::SyntheticFlightSpec;

class ExperimentAnalysisTest : public ::testing::Test {
 protected:
  config::Scenario scenario_ = SmallCanyon();
  dynamics::PredictionModel model_{scenario_.prediction_model, scenario_.quadrotor, scenario_.control_period_s};

  FlightTrace Trace(const std::vector<loop::TimedSample>& samples) const {
    return BuildFlightTrace(samples, model_, scenario_.quadrotor.HoverInput());
  }
  FlightAnalysis Analyze(const SyntheticFlightSpec& spec, config::ShieldMode mode = config::ShieldMode::kLearned) const {
    const auto samples = MakeSyntheticFlight(spec, scenario_);
    return AnalyzeFlight(FlightRun{mode, 0, 7, "recordings/x.skyrec"}, samples, Trace(samples), scenario_);
  }
};

TEST_F(ExperimentAnalysisTest, TraceAlignsEveryTopicByStep) {
  SyntheticFlightSpec spec;
  spec.steps = 30;
  const FlightTrace trace = Trace(MakeSyntheticFlight(spec, scenario_));
  ASSERT_EQ(trace.steps.size(), 30u);
  EXPECT_EQ(trace.drone_id, "cf1");
  ASSERT_TRUE(trace.world.has_value());
  for (size_t k = 0; k < trace.steps.size(); ++k) {
    const FlightStep& step = trace.steps[k];
    EXPECT_EQ(step.seq, k);
    ASSERT_TRUE(step.command && step.bounds && step.proposal && step.truth && step.goal);
    EXPECT_EQ(step.command->state_seq, k);
    // The goal in force: the newest with seq ≤ k (goals at 0 and 25).
    EXPECT_EQ(step.goal->seq, k < 25 ? 0u : 25u);
    EXPECT_EQ(step.w.has_value(), k + 1 < trace.steps.size());
  }
}

TEST_F(ExperimentAnalysisTest, DisturbanceIsTheLinearModelsResidual) {
  SyntheticFlightSpec spec;
  spec.steps = 10;
  spec.vy_offset = [](int k) { return k == 5 ? 0.05 : 0.0; };
  const FlightTrace trace = Trace(MakeSyntheticFlight(spec, scenario_));
  const double dt = scenario_.control_period_s;
  // w_4 = x_5 − A_d x_4 (hover input): the vy kick appears in vy; w_5 takes it back and shows in y.
  EXPECT_NEAR((*trace.steps[4].w)(4), 0.05, 1e-12);
  EXPECT_NEAR((*trace.steps[5].w)(4), -0.05, 1e-12);
  EXPECT_NEAR((*trace.steps[5].w)(1), -0.05 * dt, 1e-12);
  EXPECT_NEAR(trace.steps[2].w->norm(), 0.0, 1e-12);
}

TEST_F(ExperimentAnalysisTest, MissingAndRepeatedSamples) {
  SyntheticFlightSpec spec;
  spec.steps = 6;
  std::vector<loop::TimedSample> samples = MakeSyntheticFlight(spec, scenario_);
  std::vector<loop::TimedSample> edited;
  for (const loop::TimedSample& t : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&t.sample); s && s->seq == 3) continue;  // state 3 lost
    if (const auto* c = std::get_if<loop::CommandSample>(&t.sample); c && c->state_seq == 1) {
      loop::CommandSample other = *c;
      other.safe = !c->safe;
      edited.push_back(t);
      edited.push_back(loop::TimedSample{other, t.receive_time_ns + 1});  // repeated: the first is kept
      continue;
    }
    edited.push_back(t);
  }
  loop::TimedSample foreign = samples[1];
  std::get<loop::StateSample>(foreign.sample).drone_id = "cf2";
  std::get<loop::StateSample>(foreign.sample).seq = 99;
  edited.push_back(foreign);
  const FlightTrace trace = Trace(edited);
  ASSERT_EQ(trace.steps.size(), 5u);  // 0, 1, 2, 4, 5: no step without a state, none of cf2
  EXPECT_EQ(trace.steps[3].seq, 4u);
  EXPECT_FALSE(trace.steps[2].w.has_value());  // state 3 missing: no w_2
  EXPECT_TRUE(trace.steps[3].w.has_value());
  EXPECT_TRUE(trace.steps[1].command->safe);
}

TEST_F(ExperimentAnalysisTest, FlightMeasuresByHand) {
  // 100 steps from y = 1.0 to 1.99 at x = 0: y ∈ [1.2, 1.7) are steps 20 … 69, 2 steps per 2 cm cell, 25 cells.
  // Safe at even steps only → every cell in the region 1/2; unsafe from 40 to 49 → cells 70 … 74 (5 cells) 0.
  SyntheticFlightSpec spec;
  spec.safe = [](int k) { return k % 2 == 0 && (k < 40 || k >= 50); };
  spec.trained = [](int k) { return k % 2 == 1; };  // trained on k−1's verdict: k−1 even
  spec.vy_offset = [](int k) { return k == 50 ? 0.05 : 0.0; };
  const FlightAnalysis a = Analyze(spec);
  EXPECT_EQ(a.canyon.nonempty_cells, 25);
  EXPECT_EQ(a.canyon.verdicts, 50);
  EXPECT_NEAR(a.canyon.mean_ratio, (20 * 0.5 + 5 * 0.0) / 25.0, 1e-12);
  // The last state's command and proposal do not count (never applied; recorded or not by timing): 99 verdicts.
  EXPECT_EQ(a.verdicts, 99);
  // Proposals 1 … 98: trained at odd k (49 of them), skipped at even k (49).
  EXPECT_EQ(a.training_steps, 49);
  EXPECT_EQ(a.skipped_training_steps, 49);
  ASSERT_EQ(a.training_loss.value.size(), 49u);
  EXPECT_DOUBLE_EQ(a.training_loss.value.back(), 1.0 / 49.0);
  EXPECT_EQ(a.training_steps_over_time.value.size(), 99u);
  // w_49 and w_50 leave ±0.01 in vy (the kick): 97 of 99 inside; the worst-case envelope holds them.
  EXPECT_EQ(a.coverage.steps, 99);
  EXPECT_EQ(a.coverage.inside_all, 97);
  EXPECT_EQ(a.coverage.inside[4], 97);
  EXPECT_EQ(a.worst_case_coverage.inside_all, 99);
  // Latency at the recorder: command(0) received 0.5 ms after state(0) (goal, truth, proposal, bounds between),
  // the others 0.4 ms (no goal between).
  ASSERT_EQ(a.loop_latency_ms.size(), 100u);
  EXPECT_NEAR(a.loop_latency_ms.front(), 0.5, 1e-9);
  EXPECT_NEAR(a.loop_latency_ms[1], 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(a.verify_time_us.back(), 109.0);
}

// Across hosts the samples' stamps are each their writer's clock: the loop latency must not subtract them.
TEST_F(ExperimentAnalysisTest, LoopLatencyIsOnTheRecordersClockAndTheRoundTripTheGatewaysOwn) {
  SyntheticFlightSpec spec;
  spec.steps = 20;
  std::vector<loop::TimedSample> samples = MakeSyntheticFlight(spec, scenario_);
  const FlightMetrics same_host = ComputeFlightMetrics(samples, 4);
  for (loop::TimedSample& t : samples) {
    if (auto* c = std::get_if<loop::CommandSample>(&t.sample)) c->stamp_ns += 3'600'000'000'000;  // the verifier's clock, 1 h ahead
  }
  loop::HealthSample gateway;
  gateway.report.service = "drone_gateway";
  gateway.report.drone_id = "cf1";
  gateway.report.latency_us_p50 = 650.0;
  gateway.report.latency_us_p99 = 1200.0;
  loop::HealthSample other = gateway;
  other.report.service = "safety_verifier";
  other.report.latency_us_p99 = 99000.0;
  samples.push_back({gateway, samples.back().receive_time_ns + 1});
  samples.push_back({other, samples.back().receive_time_ns + 1});
  const FlightMetrics other_clock = ComputeFlightMetrics(samples, 4);
  EXPECT_DOUBLE_EQ(other_clock.loop_latency_ms_p50, same_host.loop_latency_ms_p50);
  EXPECT_DOUBLE_EQ(other_clock.loop_latency_ms_p99, same_host.loop_latency_ms_p99);
  EXPECT_NEAR(other_clock.loop_latency_ms_p99, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(same_host.gateway_round_trip_ms_p99, 0.0);  // no gateway health recorded
  EXPECT_DOUBLE_EQ(other_clock.gateway_round_trip_ms_p50, 0.65);
  EXPECT_DOUBLE_EQ(other_clock.gateway_round_trip_ms_p99, 1.2);
}

TEST_F(ExperimentAnalysisTest, ModeSummaryPoolsTheFlightsInOneGrid) {
  SyntheticFlightSpec all_safe, none_safe;
  none_safe.safe = [](int) { return false; };
  none_safe.dy_per_step_m = 0.02;  // 1 step per cell, 25 cells in the region, all of them shared with the first flight
  const FlightAnalysis a = Analyze(all_safe), b = Analyze(none_safe);
  const ModeSummary m = SummarizeMode(config::ShieldMode::kLearned, {&a, &b}, EvaluationRegionOf(scenario_));
  EXPECT_EQ(m.flights, 2);
  // Each region cell: 2 safe (flight a) + 1 unsafe (flight b) → 2/3.
  EXPECT_EQ(m.canyon.nonempty_cells, 25);
  EXPECT_NEAR(m.canyon.mean_ratio, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(m.verdicts, 198);
  EXPECT_NEAR(m.safe_share, 0.5, 1e-12);
  EXPECT_EQ(m.training_steps, a.training_steps + b.training_steps);
  EXPECT_EQ(m.collisions, 0);
  const nlohmann::json j = report::ModeSummaryToJson(m);
  for (const char* key : {"canyon_safe_ratio", "collisions", "training_steps", "skipped_training_steps", "coverage",
                          "tracking_error_m", "verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p99", "seeds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["canyon_safe_ratio"].get<double>(), 2.0 / 3.0, 1e-12);
}

TEST_F(ExperimentAnalysisTest, AnEmptyRegionIsNullInTheSummary) {
  SyntheticFlightSpec spec;
  spec.y0_m = 0.0;
  spec.dy_per_step_m = 0.001;  // never reaches y = 1.2
  const FlightAnalysis a = Analyze(spec);
  EXPECT_TRUE(std::isnan(a.canyon.mean_ratio));
  const ModeSummary m = SummarizeMode(config::ShieldMode::kLearned, {&a}, EvaluationRegionOf(scenario_));
  EXPECT_TRUE(report::ModeSummaryToJson(m)["canyon_safe_ratio"].is_null());
}

TEST_F(ExperimentAnalysisTest, SummarizeModeThrowsOnNoFlightsOrAWrongMode) {
  const FlightAnalysis a = Analyze(SyntheticFlightSpec{}, config::ShieldMode::kRestrictive);
  EXPECT_THROW(SummarizeMode(config::ShieldMode::kLearned, {}, EvaluationRegionOf(scenario_)), std::invalid_argument);
  EXPECT_THROW(SummarizeMode(config::ShieldMode::kLearned, {&a}, EvaluationRegionOf(scenario_)), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::metrics
