// Verdict validity (DESIGN §3) of small synthetic flights with hand-counted answers: which safe verdicts' windows
// held, which did not, which are undecidable (end of flight, a lost state, the floor, an unknown box), per region.
#include "dynamics/prediction_model.h"
#include "metrics/verdict_validity.h"

#include <cmath>

#include <gtest/gtest.h>

#include "dynamics/linear_model.h"
#include "metrics/flight_analysis.h"
#include "metrics/mode_summary.h"
#include "report/summary_json.h"
#include "synthetic_flight.h"

namespace skyshield::metrics {
namespace {

using testing::MakeSyntheticFlight;
using testing::SmallCanyon;
using testing::SyntheticFlightSpec;

class VerdictValidityTest : public ::testing::Test {
 protected:
  config::Scenario scenario_ = SmallCanyon();
  dynamics::PredictionModel model_{scenario_.prediction_model, scenario_.quadrotor, scenario_.control_period_s};
  int N_ = scenario_.shield.horizon_steps;

  FlightTrace Trace(const std::vector<loop::TimedSample>& samples) const {
    return BuildFlightTrace(samples, model_, scenario_.quadrotor.HoverInput());
  }

  /// 30 steps from y = 0.855 (open space up to step 14), all verdicts safe, bounds ±0.01 on vy; from step 20 on
  /// the measured vy is 0.05 higher, so w_19 (vy) = 0.05 is the one value outside its box.
  static SyntheticFlightSpec OneMissAtStep19() {
    SyntheticFlightSpec spec;
    spec.steps = 30;
    spec.y0_m = 0.855;
    spec.vy_offset = [](int k) { return k >= 20 ? 0.05 : 0.0; };
    return spec;
  }
};

TEST_F(VerdictValidityTest, HandCountedWindows) {
  ASSERT_EQ(N_, 10);
  const FlightTrace trace = Trace(MakeSyntheticFlight(OneMissAtStep19(), scenario_));
  ASSERT_TRUE(trace.steps[19].w && std::abs((*trace.steps[19].w)(4) - 0.05) < 1e-9);
  const RegionValidity v = MeasureVerdictValidity(trace, N_, scenario_);
  const learning::ValidityCounts& all = v.whole_flight;
  // Verdicts 0 … 28 count (the last state's never does). Window k = w_k … w_{k+9}; w_0 … w_28 exist.
  EXPECT_EQ(all.verdicts, 29);
  // Decided: k + 9 <= 28 → k = 0 … 19. Invalid: the windows that contain w_19, k = 10 … 19 (k = 10 misses at its
  // last step); valid k = 0 … 9 (window 9 ends at w_18).
  EXPECT_EQ(all.valid, 10);
  EXPECT_EQ(all.invalid, 10);
  EXPECT_EQ(all.missed[4], 10);
  EXPECT_EQ(all.missed[3], 0);
  // k = 20 … 28 straddle the end of the flight: undecidable, not valid.
  EXPECT_EQ(all.undecidable_end, 9);
  EXPECT_EQ(all.undecidable(), 9);
  EXPECT_DOUBLE_EQ(all.Validity(), 0.5);
  EXPECT_EQ(all.values_outside, 10);
  EXPECT_EQ(all.values_checked, 20 * 6 * N_);
  // Open space: verdicts 0 … 14 (y < 1.0): valid 0 … 9, invalid 10 … 14. Nothing reaches the narrow part.
  EXPECT_EQ(v.open_space.valid, 10);
  EXPECT_EQ(v.open_space.invalid, 5);
  EXPECT_EQ(v.open_space.undecidable(), 0);
  EXPECT_EQ(v.narrow_part.verdicts, 0);
  EXPECT_TRUE(std::isnan(v.narrow_part.Validity()));
}

TEST_F(VerdictValidityTest, ABoxWhoseEdgeIsExactlyTheDisturbanceHolds) {
  FlightTrace trace = Trace(MakeSyntheticFlight(OneMissAtStep19(), scenario_));
  const double w19 = (*trace.steps[19].w)(4);
  for (FlightStep& step : trace.steps) step.bounds->upper(4) = w19;  // w_19 on the boundary
  const RegionValidity v = MeasureVerdictValidity(trace, N_, scenario_);
  EXPECT_EQ(v.whole_flight.valid, 20);
  EXPECT_EQ(v.whole_flight.invalid, 0);
  for (FlightStep& step : trace.steps) step.bounds->upper(4) = std::nextafter(w19, 0.0);  // just inside w_19
  EXPECT_EQ(MeasureVerdictValidity(trace, N_, scenario_).whole_flight.invalid, 10);
}

TEST_F(VerdictValidityTest, UnsafeVerdictsOpenNoWindowButEveryLearnedBoxDoesWithTheOtherSelection) {
  SyntheticFlightSpec spec = OneMissAtStep19();
  spec.safe = [](int k) { return k < 10; };
  const FlightTrace trace = Trace(MakeSyntheticFlight(spec, scenario_));
  const RegionValidity v = MeasureVerdictValidity(trace, N_, scenario_);
  EXPECT_EQ(v.whole_flight.verdicts, 10);
  EXPECT_EQ(v.whole_flight.valid, 10);
  EXPECT_DOUBLE_EQ(v.whole_flight.Validity(), 1.0);
  // Every step's bounds are LEARNED: the same windows as all-safe verdicts.
  const RegionValidity boxes = MeasureVerdictValidity(trace, N_, scenario_, WindowSelection::kLearnedBoxes);
  EXPECT_EQ(boxes.whole_flight.valid, 10);
  EXPECT_EQ(boxes.whole_flight.invalid, 10);
  EXPECT_EQ(boxes.whole_flight.undecidable_end, 9);
}

TEST_F(VerdictValidityTest, ALostStateMakesTheWindowsAcrossItUndecidable) {
  SyntheticFlightSpec spec = OneMissAtStep19();
  spec.vy_offset = [](int) { return 0.0; };
  std::vector<loop::TimedSample> samples;
  for (const loop::TimedSample& t : MakeSyntheticFlight(spec, scenario_)) {
    if (const auto* s = std::get_if<loop::StateSample>(&t.sample); s && s->seq == 15) continue;  // state 15 lost
    samples.push_back(t);
  }
  const RegionValidity v = MeasureVerdictValidity(Trace(samples), N_, scenario_);
  // w_14 and w_15 do not exist: windows 5 … 14 lose a value (missing), verdict 15 has no step at all. After the
  // gap, windows 16 … 19 close at w_25 … w_28; 20 … 28 straddle the end. Windows 0 … 4 end by w_13: valid.
  EXPECT_EQ(v.whole_flight.valid, 5 + 4);
  EXPECT_EQ(v.whole_flight.invalid, 0);
  EXPECT_EQ(v.whole_flight.undecidable_missing, 10);
  EXPECT_EQ(v.whole_flight.undecidable_end, 9);
}

TEST_F(VerdictValidityTest, GroundContactAndUnknownBoxesAreUndecidable) {
  SyntheticFlightSpec spec = OneMissAtStep19();
  spec.vy_offset = [](int) { return 0.0; };
  FlightTrace trace = Trace(MakeSyntheticFlight(spec, scenario_));
  const double rest_z = scenario_.sim.world.floor_z_m() + scenario_.sim.drone.footprint_half_extents_m.z();
  trace.steps[25].truth->true_position_m.z() = rest_z + 0.5 * kGroundMarginM;  // steps 24→25 and 25→26 near the floor
  trace.steps[3].command->bounds_kind = loop::BoundsKind::kWarmup;  // not the recorded sample's kind: unknown box
  const RegionValidity v = MeasureVerdictValidity(trace, N_, scenario_);
  EXPECT_EQ(v.whole_flight.undecidable_unknown_box, 1);
  // w_24 is spoiled: windows 15 … 23 (opened before it, still open) are undecidable, 24 too (opened at 24);
  // 25 opens and w_25 spoils it. Windows 0 … 14 (but 3) close by w_23.
  EXPECT_EQ(v.whole_flight.undecidable_ground, 11);
  EXPECT_EQ(v.whole_flight.valid, 14);
  EXPECT_EQ(v.whole_flight.undecidable_end, 3);  // 26, 27, 28
}

TEST_F(VerdictValidityTest, WhichBoxAVerdictUsed) {
  const FlightTrace trace = Trace(MakeSyntheticFlight(OneMissAtStep19(), scenario_));
  FlightStep step = trace.steps[0];
  const sim::DisturbanceEnvelope& envelope = scenario_.worst_case_envelope;
  ASSERT_TRUE(BoxUsedByVerdict(step, envelope).has_value());
  EXPECT_EQ(BoxUsedByVerdict(step, envelope)->upper(4), 0.01);  // the step's own bounds
  step.command->bounds_kind = loop::BoundsKind::kWorstCase;      // the verifier's fallback: the envelope
  EXPECT_EQ(BoxUsedByVerdict(step, envelope)->upper, envelope.upper);
  step.bounds.reset();
  EXPECT_EQ(BoxUsedByVerdict(step, envelope)->lower, envelope.lower);
  step.command->bounds_kind = loop::BoundsKind::kLearned;  // learned, but not the sample of this step
  EXPECT_FALSE(BoxUsedByVerdict(step, envelope).has_value());
  step.command.reset();
  EXPECT_FALSE(BoxUsedByVerdict(step, envelope).has_value());
  EXPECT_THROW(MeasureVerdictValidity(trace, 0, scenario_), std::invalid_argument);
}

TEST_F(VerdictValidityTest, TheSummaryCarriesValidityPerRegionAndMode) {
  const auto samples = MakeSyntheticFlight(OneMissAtStep19(), scenario_);
  const FlightAnalysis a = AnalyzeFlight(FlightRun{config::ShieldMode::kLearned, 0, 7, "recordings/x.skyrec"}, samples,
                                         Trace(samples), scenario_);
  EXPECT_EQ(a.validity.whole_flight.valid, 10);
  const ModeSummary m = SummarizeMode(config::ShieldMode::kLearned, {&a, &a}, EvaluationRegionOf(scenario_));
  EXPECT_EQ(m.validity.whole_flight.valid, 20);
  const nlohmann::json j = report::ModeSummaryToJson(m);
  EXPECT_DOUBLE_EQ(j.at("verdict_validity").get<double>(), 0.5);
  const nlohmann::json& detail = j.at("verdict_validity_detail");
  EXPECT_DOUBLE_EQ(detail.at("open_space").at("validity").get<double>(), 10.0 / 15.0);
  EXPECT_TRUE(detail.at("narrow_part").at("validity").is_null());
  EXPECT_EQ(detail.at("whole_flight").at("undecidable_reasons").at("end_of_flight").get<int>(), 18);
  EXPECT_DOUBLE_EQ(detail.at("whole_flight").at("per_value_miss_rate").get<double>(), 20.0 / (40.0 * 60.0));
  EXPECT_NEAR(detail.at("whole_flight").at("implied_per_value_miss_rate").get<double>(), 1.0 - std::pow(0.5, 1.0 / 60.0),
              1e-15);
  EXPECT_DOUBLE_EQ(detail.at("whole_flight").at("missed_per_component")[4].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(report::FlightAnalysisToJson(a).at("verdict_validity").get<double>(), 0.5);
  EXPECT_EQ(j.at("bound_rule"), "PAPER_K3");
  EXPECT_EQ(report::ModeSummaryToJson(SummarizeMode(config::ShieldMode::kLearned, {&a}, EvaluationRegionOf(scenario_),
                                                    learning::BoundRule::kCalibrated))
                .at("bound_rule"),
            "CALIBRATED");
}

}  // namespace
}  // namespace skyshield::metrics
