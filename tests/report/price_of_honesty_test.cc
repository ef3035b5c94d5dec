// The price of honesty's re-decision (common/report/price_of_honesty.h) against the live verifier's own verdicts:
// small synthetic runs of the safety verifier core (tests/safety_verifier/synthetic_run.h, the live node's timing
// simulated) whose predictor publishes a DLU's μ̂ ± 3σ̂ (then DLU k = 3 must re-make every recorded verdict) or the
// worst case (then a fixed box of scale 1.0 must).
#include "report/price_of_honesty.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "dynamics/prediction_model.h"
#include "metrics/flight_analysis.h"
#include "metrics/flight_trace.h"
#include "synthetic_run.h"

namespace skyshield::report {
namespace {

constexpr uint64_t kSteps = 80;

/// The DLU's bounds as it publishes them: on the learned dimensions [μ̂ − 3σ̂, μ̂ + 3σ̂] ∩ envelope with σ̂ a
/// varying share of the envelope's half-width, the envelope elsewhere.
/// Every step's bounds are sent: after a gap of several steps the lockstep verifier presumes the predictor dead and
/// decides without waiting for bounds(k), with the newest fresh ones (k − 1), and a recording cannot tell which of
/// two LEARNED samples a verdict used.
void DluK3Bounds(uint64_t k, const config::Scenario& scenario, loop::BoundsSample& b, bool& send) {
  send = true;
  const sim::DisturbanceEnvelope& env = scenario.worst_case_envelope;
  b.lower = env.lower;
  b.upper = env.upper;
  b.mean = 0.5 * (env.lower + env.upper);
  b.std_dev = (env.upper - env.lower) / 6.0;
  if (k < 3) {
    b.kind = loop::BoundsKind::kWarmup;
    return;
  }
  b.kind = loop::BoundsKind::kLearned;
  const double share = 0.1 + 0.05 * static_cast<double>(k % 7);  // 0.1 … 0.4 of the half-width
  for (const int i : scenario.dlu.learned_dimensions) {
    b.mean(i) = 0.1 * env.upper(i) * std::sin(0.4 * static_cast<double>(k));
    b.std_dev(i) = share * 0.5 * (env.upper(i) - env.lower(i)) / 3.0;
    b.lower(i) = std::clamp(b.mean(i) - 3.0 * b.std_dev(i), env.lower(i), env.upper(i));
    b.upper(i) = std::clamp(b.mean(i) + 3.0 * b.std_dev(i), env.lower(i), env.upper(i));
  }
}

/// With the usual gaps: the verifier's fallback is the worst case too.
void WorstCaseBounds(uint64_t, const config::Scenario& scenario, loop::BoundsSample& b, bool&) {
  b.lower = scenario.worst_case_envelope.lower;
  b.upper = scenario.worst_case_envelope.upper;
  b.kind = loop::BoundsKind::kWorstCase;
}

struct Recorded {
  config::Scenario scenario;
  dynamics::PredictionModel model;
  metrics::FlightTrace trace;
};

/// The run's trace, as the report builds it from a recording.
Recorded Record(const synthetic::BoundsRewrite& rewrite) {
  const synthetic::SyntheticRun run = synthetic::MakeSyntheticRunWithBounds(SKYSHIELD_SOURCE_DIR, kSteps, 1, rewrite);
  const dynamics::PredictionModel model(run.scenario.prediction_model, run.scenario.quadrotor, run.scenario.control_period_s);
  metrics::FlightTrace trace = metrics::BuildFlightTrace(run.recorded, model, run.scenario.quadrotor.HoverInput());
  return {run.scenario, model, std::move(trace)};
}

const HonestyOutcome& Outcome(const PriceOfHonesty& price, HonestyRule::Kind kind, double parameter) {
  for (const HonestyOutcome& o : price.outcomes()) {
    if (o.rule.kind == kind && o.rule.parameter == parameter) return o;
  }
  throw std::runtime_error("no such rule");
}

TEST(PriceOfHonesty, DluK3RemakesTheRecordedVerdictsOfTheLearnedBounds) {
  const Recorded r = Record(DluK3Bounds);
  PriceOfHonesty price(r.scenario, r.model, DefaultHonestyRules());
  price.AddFlight(r.trace);
  EXPECT_EQ(price.flights(), 1);
  const HonestyOutcome& k3 = Outcome(price, HonestyRule::Kind::kDluSigma, 3.0);
  ASSERT_GT(k3.verdicts, 40);
  EXPECT_EQ(k3.agree_with_recording, k3.verdicts);
  EXPECT_DOUBLE_EQ(k3.Agreement(), 1.0);
  // The recorded run has safe and replaced verdicts both, so the agreement is not that of a constant.
  EXPECT_GT(k3.safe, 0);
  EXPECT_LT(k3.safe, k3.verdicts);
  // Wider boxes prove less: the safe verdicts fall with k and with the fixed box's scale.
  EXPECT_LE(Outcome(price, HonestyRule::Kind::kDluSigma, 6.0).safe, Outcome(price, HonestyRule::Kind::kDluSigma, 4.0).safe);
  EXPECT_LE(Outcome(price, HonestyRule::Kind::kDluSigma, 4.0).safe, k3.safe);
  EXPECT_LE(k3.safe, Outcome(price, HonestyRule::Kind::kDluSigma, 2.0).safe);
  EXPECT_LE(Outcome(price, HonestyRule::Kind::kFixedBox, 1.0).safe, Outcome(price, HonestyRule::Kind::kFixedBox, 0.3).safe);
}

TEST(PriceOfHonesty, AFixedBoxOfScaleOneRemakesTheRestrictiveVerdicts) {
  const Recorded r = Record(WorstCaseBounds);
  PriceOfHonesty price(r.scenario, r.model, {{HonestyRule::Kind::kFixedBox, 1.0}, {HonestyRule::Kind::kFixedBox, 0.3}});
  price.AddFlight(r.trace);
  const HonestyOutcome& whole = price.outcomes()[0];
  ASSERT_GT(whole.verdicts, 40);
  EXPECT_EQ(whole.agree_with_recording, whole.verdicts);
  // Without learned bounds the DLU rule is the worst case too.
  PriceOfHonesty dlu(r.scenario, r.model, {{HonestyRule::Kind::kDluSigma, 3.0}});
  dlu.AddFlight(r.trace);
  EXPECT_EQ(dlu.outcomes()[0].safe, whole.safe);
  EXPECT_EQ(dlu.outcomes()[0].agree_with_recording, whole.verdicts);
}

TEST(PriceOfHonesty, TheRulesBoxes) {
  const config::Scenario scenario = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR, 1).scenario;
  const sim::DisturbanceEnvelope& env = scenario.worst_case_envelope;
  metrics::FlightStep step;
  const metrics::DisturbanceBox fixed = HonestyBox({HonestyRule::Kind::kFixedBox, 0.35}, step, env, {3, 4, 5});
  EXPECT_TRUE(fixed.upper.isApprox(0.35 * env.upper));
  EXPECT_TRUE(fixed.lower.isApprox(0.35 * env.lower));
  // No bounds sample: the DLU rule gives the envelope.
  const metrics::DisturbanceBox none = HonestyBox({HonestyRule::Kind::kDluSigma, 3.0}, step, env, {3, 4, 5});
  EXPECT_EQ(none.upper, env.upper);
  loop::BoundsSample b;
  b.kind = loop::BoundsKind::kLearned;
  b.mean.setConstant(0.001);
  b.std_dev.setConstant(0.002);
  b.std_dev(5) = 1.0;  // far wider than the envelope: clipped
  step.bounds = b;
  const metrics::DisturbanceBox learned = HonestyBox({HonestyRule::Kind::kDluSigma, 2.0}, step, env, {3, 4, 5});
  EXPECT_DOUBLE_EQ(learned.upper(3), 0.005);
  EXPECT_DOUBLE_EQ(learned.lower(4), -0.003);
  EXPECT_DOUBLE_EQ(learned.upper(5), env.upper(5));
  EXPECT_DOUBLE_EQ(learned.lower(5), env.lower(5));
  EXPECT_EQ(learned.upper(0), env.upper(0));  // not learned: the envelope
  step.bounds->kind = loop::BoundsKind::kWarmup;
  EXPECT_EQ(HonestyBox({HonestyRule::Kind::kDluSigma, 2.0}, step, env, {3, 4, 5}).upper, env.upper);
}

TEST(PriceOfHonesty, DefaultRulesJsonAndRefusals) {
  const std::vector<HonestyRule> rules = DefaultHonestyRules();
  ASSERT_EQ(rules.size(), 10u);
  EXPECT_EQ(rules.front().Name(), "fixed_box");
  EXPECT_EQ(rules.front().parameter, 0.3);
  EXPECT_EQ(rules.back().Name(), "dlu_k");
  EXPECT_EQ(rules.back().parameter, 6.0);
  EXPECT_EQ(rules[1].Label(), "fixed box 0.35 × envelope");
  EXPECT_EQ(rules[7].Label(), "DLU μ̂ ± 3σ̂");

  const Recorded r = Record(DluK3Bounds);
  const std::vector<HonestyRule> negative = {{HonestyRule::Kind::kDluSigma, -1.0}};
  EXPECT_THROW(PriceOfHonesty(r.scenario, r.model, std::vector<HonestyRule>{}), std::invalid_argument);
  EXPECT_THROW(PriceOfHonesty(r.scenario, r.model, negative), std::invalid_argument);
  PriceOfHonesty price(r.scenario, r.model, rules);
  price.AddFlight(r.trace);
  const nlohmann::json j = PriceOfHonestyToJson(price, metrics::EvaluationRegionOf(r.scenario));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), rules.size());
  for (const nlohmann::json& p : j) {
    for (const char* key : {"rule", "parameter", "label", "canyon_safe_ratio", "canyon_cells", "verdict_validity",
                            "verdict_validity_open_space", "verdict_validity_narrow_part", "safe_verdicts",
                            "decided_safe_verdicts", "verdicts", "safe_share", "agree_with_recorded"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
  }
  EXPECT_EQ(j[7]["rule"], "dlu_k");
  EXPECT_EQ(j[7]["agree_with_recorded"], 1.0);
  EXPECT_EQ(j[7]["safe_verdicts"], Outcome(price, HonestyRule::Kind::kDluSigma, 3.0).safe);
}

}  // namespace
}  // namespace skyshield::report
