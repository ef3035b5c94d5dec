#include "learning/disturbance_learning_unit.h"

#include <climits>
#include <cmath>

#include <gtest/gtest.h>

#include "synthetic_flight.h"

namespace skyshield::learning {
namespace {

using testing::SetSyntheticEnvelope;
using testing::SimulateSyntheticFlight;
using testing::SyntheticFlight;

DluConfig SyntheticConfig() {
  DluConfig cfg;
  SetSyntheticEnvelope(&cfg);
  return cfg;
}

DisturbanceLearningUnit MakeDlu(const DluConfig& cfg, const SyntheticFlight& f) {
  return DisturbanceLearningUnit(cfg, f.model.A_d, f.model.B_d, f.model.u_hover);
}

void ObserveStep(DisturbanceLearningUnit* dlu, const SyntheticFlight& f, size_t t) {
  dlu->Observe(f.states[t], f.inputs[t > 0 ? t - 1 : 0]);
}

void ExpectEnvelope(const DisturbanceBounds& b, const DluConfig& cfg) {
  EXPECT_EQ(b.lower, cfg.worst_case_lower);
  EXPECT_EQ(b.upper, cfg.worst_case_upper);
}

// Figures on this flight (6000 steps, N = 10, k = 3, default SGD), second half: learned bounds
// are 10.3–10.7 % of the envelope's width (≈ 9.5× narrower), with per-dimension coverage
// 97.4 % (vx), 96.6 % (vy), 98.7 % (vz).
TEST(DisturbanceLearningUnitTest, LearnedBoundsAreMuchNarrowerThanWorstCaseWithHighCoverage) {
  const SyntheticFlight f = SimulateSyntheticFlight(6000, 42);
  const DluConfig cfg = SyntheticConfig();
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  State width_sum = State::Zero();
  int learned = 0;
  Coverage at_half;
  for (size_t t = 0; t < f.states.size(); ++t) {
    ObserveStep(&dlu, f, t);
    if (t == 3000) at_half = dlu.coverage();
    const DisturbanceBounds b = dlu.PredictBounds();
    if (t >= 3000 && b.kind == BoundsKind::LEARNED) {
      width_sum += b.Width();
      ++learned;
    }
  }
  ASSERT_GT(learned, 2900);
  const State worst_width = cfg.worst_case_upper - cfg.worst_case_lower;
  const Coverage& c = dlu.coverage();
  const std::int64_t steps = c.learned.steps - at_half.learned.steps;
  for (int i = 3; i < 6; ++i) {
    const double ratio = width_sum(i) / learned / worst_width(i);
    const double coverage =
        static_cast<double>(c.learned.inside[i] - at_half.learned.inside[i]) / steps;
    RecordProperty(std::string("width_ratio_") + kStateNames[i], std::to_string(ratio));
    RecordProperty(std::string("coverage_") + kStateNames[i], std::to_string(coverage));
    EXPECT_LT(ratio, 0.15) << kStateNames[i];
    EXPECT_GT(coverage, 0.95) << kStateNames[i];
  }
  // The position components have no model and keep the envelope.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(width_sum(i) / learned, worst_width(i), 1e-12);
  // The envelope is a true worst case of this flight.
  EXPECT_EQ(c.worst_case.inside_all, c.worst_case.steps);
  RecordProperty("coverage_all", std::to_string(
      static_cast<double>(c.learned.inside_all - at_half.learned.inside_all) / steps));
  EXPECT_GT(c.learned.Share(), 0.9);
}

TEST(DisturbanceLearningUnitTest, LearnedBoundsStayInsideEnvelopeWithNonNegativeStd) {
  const SyntheticFlight f = SimulateSyntheticFlight(1500, 5);
  DluConfig cfg = SyntheticConfig();
  cfg.k_sigma = 50.0;  // large k so that clipping into the envelope happens
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  int learned = 0, clipped = 0;
  for (size_t t = 0; t < f.states.size(); ++t) {
    ObserveStep(&dlu, f, t);
    const DisturbanceBounds b = dlu.PredictBounds();
    ASSERT_TRUE((b.lower.array() >= cfg.worst_case_lower.array()).all());
    ASSERT_TRUE((b.upper.array() <= cfg.worst_case_upper.array()).all());
    ASSERT_TRUE((b.lower.array() <= b.upper.array()).all());
    ASSERT_TRUE((b.std.array() >= 0.0).all());
    if (b.kind == BoundsKind::LEARNED) {
      ++learned;
      for (int i = 3; i < 6; ++i) {
        if (b.lower(i) == cfg.worst_case_lower(i) || b.upper(i) == cfg.worst_case_upper(i)) {
          ++clipped;
        }
      }
    }
  }
  EXPECT_GT(learned, 1000);
  EXPECT_GT(clipped, 0);
}

TEST(DisturbanceLearningUnitTest, RestrictiveModeEqualsWorstCaseAlways) {
  const SyntheticFlight f = SimulateSyntheticFlight(800, 1);
  DluConfig cfg = SyntheticConfig();
  cfg.restrictive = true;
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::WORST_CASE);
  ExpectEnvelope(dlu.PredictBounds(), cfg);
  for (size_t t = 0; t < f.states.size(); ++t) {
    ObserveStep(&dlu, f, t);
    const DisturbanceBounds b = dlu.PredictBounds();
    ASSERT_EQ(b.kind, BoundsKind::WORST_CASE);
    ExpectEnvelope(b, cfg);
  }
  EXPECT_EQ(dlu.coverage().learned.steps, 0);
  EXPECT_EQ(dlu.coverage().in_force.inside_all, dlu.coverage().worst_case.inside_all);
}

TEST(DisturbanceLearningUnitTest, WarmUpPublishesWorstCaseBoundsOfKindWarmup) {
  const SyntheticFlight f = SimulateSyntheticFlight(200, 2);
  const DluConfig cfg = SyntheticConfig();  // N = 10, min_training_samples = 50
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::WARMUP);
  ExpectEnvelope(dlu.PredictBounds(), cfg);
  // The first sample is trainable at 2N + 1 = 21 states; 50 samples at 70 observations.
  for (int k = 1; k <= 100; ++k) {
    ObserveStep(&dlu, f, k - 1);
    const DisturbanceBounds b = dlu.PredictBounds();
    if (k < 70) {
      ASSERT_EQ(b.kind, BoundsKind::WARMUP) << k;
      ExpectEnvelope(b, cfg);
    } else {
      ASSERT_EQ(b.kind, BoundsKind::LEARNED) << k;
    }
  }
  EXPECT_EQ(dlu.statistics().samples_trained, 3 * (100 - 20));
  EXPECT_EQ(dlu.statistics().observations, 100);
}

TEST(DisturbanceLearningUnitTest, NonFiniteInputIsRejectedAndDoesNotPoisonTheModel) {
  const SyntheticFlight f = SimulateSyntheticFlight(300, 3);
  const DluConfig cfg = SyntheticConfig();
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  DisturbanceLearningUnit twin = MakeDlu(cfg, f);
  for (size_t t = 0; t < 150; ++t) {
    ObserveStep(&dlu, f, t);
    ObserveStep(&twin, f, t);
  }
  State bad_x = f.states[150];
  bad_x(4) = NAN;
  EXPECT_THROW(dlu.Observe(bad_x, f.inputs[149]), std::invalid_argument);
  EXPECT_THROW(dlu.Observe(f.states[150], Input(0.3, INFINITY, 0.0)), std::invalid_argument);
  EXPECT_THROW(dlu.Observe(State::Constant(1e7), f.inputs[149]), std::invalid_argument);
  EXPECT_THROW(dlu.Observe(f.states[150], Input(2e6, 0.0, 0.0)), std::invalid_argument);
  for (size_t t = 150; t < 300; ++t) {
    ObserveStep(&dlu, f, t);
    ObserveStep(&twin, f, t);
  }
  // Identical to a unit that never saw the bad samples.
  for (int d : cfg.learned_dimensions) {
    EXPECT_EQ(dlu.mean_model(d).coef(), twin.mean_model(d).coef());
    EXPECT_EQ(dlu.std_model(d).intercept(), twin.std_model(d).intercept());
  }
  EXPECT_EQ(dlu.PredictBounds().lower, twin.PredictBounds().lower);
  EXPECT_EQ(dlu.statistics().observations, 300);
  EXPECT_EQ(dlu.coverage().in_force.steps, twin.coverage().in_force.steps);
}

TEST(DisturbanceLearningUnitTest, ResetHistoryGivesWorstCaseUntilFeaturesExistAgain) {
  const SyntheticFlight f = SimulateSyntheticFlight(400, 4);
  const DluConfig cfg = SyntheticConfig();
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  for (size_t t = 0; t < 200; ++t) ObserveStep(&dlu, f, t);
  ASSERT_EQ(dlu.PredictBounds().kind, BoundsKind::LEARNED);
  const std::int64_t scored = dlu.coverage().in_force.steps;
  dlu.ResetHistory();
  EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::WORST_CASE);
  for (size_t t = 250; t < 250 + static_cast<size_t>(cfg.horizon); ++t) {
    ObserveStep(&dlu, f, t);
    EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::WORST_CASE) << t;
  }
  ObserveStep(&dlu, f, 250 + cfg.horizon);  // N + 1 states since the reset
  EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::LEARNED);
  // No disturbance was measured across the gap: N steps scored, not N + 1.
  EXPECT_EQ(dlu.coverage().in_force.steps, scored + cfg.horizon);
  EXPECT_EQ(dlu.statistics().history_resets, 1);
}

TEST(DisturbanceLearningUnitTest, CoverageCountsEachDisturbanceAgainstBoundsInForce) {
  const SyntheticFlight f = SimulateSyntheticFlight(1000, 6);
  DluConfig cfg = SyntheticConfig();
  cfg.k_sigma = 1.0;  // narrow bounds so there are misses to count
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  CoverageCounts expected_all, expected_learned;
  DisturbanceBounds in_force = dlu.PredictBounds();
  for (size_t t = 0; t < f.states.size(); ++t) {
    ObserveStep(&dlu, f, t);
    if (t > 0) {
      // The true disturbance of step t − 1 (the flight uses exactly A_d, B_d).
      const State& w = f.disturbances[t - 1];
      expected_all.Add(w, in_force.lower, in_force.upper);
      if (in_force.kind == BoundsKind::LEARNED) {
        expected_learned.Add(w, in_force.lower, in_force.upper);
      }
    }
    in_force = dlu.PredictBounds();
  }
  const Coverage& c = dlu.coverage();
  EXPECT_EQ(c.in_force.steps, 999);
  EXPECT_EQ(c.in_force.inside_all, expected_all.inside_all);
  EXPECT_EQ(c.in_force.inside, expected_all.inside);
  EXPECT_EQ(c.learned.steps, expected_learned.steps);
  EXPECT_EQ(c.learned.inside, expected_learned.inside);
  EXPECT_LT(c.learned.Share(4), 0.9);  // k = 1 misses often
  EXPECT_DOUBLE_EQ(c.in_force.Share(),
                   static_cast<double>(expected_all.inside_all) / expected_all.steps);
}

TEST(DisturbanceLearningUnitTest, CalibratedKKeepsCoverageAtTarget) {
  const SyntheticFlight f = SimulateSyntheticFlight(6000, 8);
  DluConfig cfg = SyntheticConfig();
  cfg.k_sigma = 1.0;
  DluConfig calibrated = cfg;
  calibrated.bound_rule = BoundRule::kWindowedCoverage;
  calibrated.calibration.target_coverage = 0.95;
  DisturbanceLearningUnit plain = MakeDlu(cfg, f);
  DisturbanceLearningUnit cal = MakeDlu(calibrated, f);
  for (size_t t = 0; t < f.states.size(); ++t) {
    ObserveStep(&plain, f, t);
    ObserveStep(&cal, f, t);
  }
  for (int i = 3; i < 6; ++i) {
    RecordProperty(std::string("calibrated_k_") + kStateNames[i], std::to_string(cal.k_sigma(i)));
    RecordProperty(std::string("k1_coverage_") + kStateNames[i],
                   std::to_string(plain.coverage().learned.Share(i)));
    RecordProperty(std::string("calibrated_coverage_") + kStateNames[i],
                   std::to_string(cal.coverage().learned.Share(i)));
    EXPECT_LT(plain.coverage().learned.Share(i), 0.85) << kStateNames[i];
    EXPECT_GT(cal.coverage().learned.Share(i), 0.93) << kStateNames[i];
    EXPECT_GT(cal.k_sigma(i), 1.0);
    EXPECT_EQ(plain.k_sigma(i), 1.0);
  }
}

// Runs the flight and checks that every failure is answered by WORST_CASE envelope bounds.
void ExpectFailuresFallBack(const DluConfig& cfg, int steps) {
  const SyntheticFlight f = SimulateSyntheticFlight(steps, 9);
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  int fallbacks = 0, learned = 0;
  for (size_t t = 0; t < f.states.size(); ++t) {
    const std::int64_t failures = dlu.statistics().model_failures;
    ObserveStep(&dlu, f, t);
    const DisturbanceBounds b = dlu.PredictBounds();
    if (dlu.statistics().model_failures > failures) {
      EXPECT_EQ(b.kind, BoundsKind::WORST_CASE);
      ExpectEnvelope(b, cfg);
      ++fallbacks;
    }
    if (b.kind == BoundsKind::LEARNED) {
      ++learned;
      // Whatever is published as LEARNED is a plausible model output.
      for (int i = 3; i < 6; ++i) ASSERT_LE(b.std(i), cfg.worst_case_upper(i) - cfg.worst_case_lower(i));
    }
    ASSERT_TRUE(b.lower.allFinite() && b.upper.allFinite());
  }
  EXPECT_GT(fallbacks, 0);
  EXPECT_GT(dlu.statistics().model_failures, 0);
}

TEST(DisturbanceLearningUnitTest, OverflowingModelFallsBackToWorstCase) {
  DluConfig cfg = SyntheticConfig();
  cfg.sgd.eta0 = 1e300;  // the first update with non-zero features overflows
  ExpectFailuresFallBack(cfg, 500);
}

TEST(DisturbanceLearningUnitTest, ImplausibleModelFallsBackToWorstCase) {
  // Far too large a step: the loss derivative is clipped (sklearn's MAX_DLOSS) so nothing
  // overflows, but the predictions leave the envelope by more than its width.
  DluConfig cfg = SyntheticConfig();
  cfg.sgd.eta0 = 5.0;
  cfg.sgd.power_t = 0.0;
  ExpectFailuresFallBack(cfg, 2000);
}

TEST(DisturbanceLearningUnitTest, NoLearnedDimensionMeansWorstCase) {
  const SyntheticFlight f = SimulateSyntheticFlight(100, 10);
  DluConfig cfg = SyntheticConfig();
  cfg.learned_dimensions.clear();
  DisturbanceLearningUnit dlu = MakeDlu(cfg, f);
  for (size_t t = 0; t < f.states.size(); ++t) ObserveStep(&dlu, f, t);
  EXPECT_EQ(dlu.PredictBounds().kind, BoundsKind::WORST_CASE);
}

TEST(DisturbanceLearningUnitTest, ConfigValidateThrowsPerPrecondition) {
  const auto expect_bad = [](auto mutate) {
    DluConfig c;
    mutate(&c);
    EXPECT_THROW(c.Validate(), std::invalid_argument);
  };
  expect_bad([](DluConfig* c) { c->horizon = 0; });
  expect_bad([](DluConfig* c) { c->learned_dimensions = {6}; });
  expect_bad([](DluConfig* c) { c->learned_dimensions = {3, 3}; });
  expect_bad([](DluConfig* c) { c->k_sigma = 0.0; });
  expect_bad([](DluConfig* c) { c->k_sigma = NAN; });
  expect_bad([](DluConfig* c) { c->worst_case_lower(3) = 1.0; });
  expect_bad([](DluConfig* c) { c->worst_case_upper(0) = INFINITY; });
  expect_bad([](DluConfig* c) { c->min_training_samples = 0; });
  expect_bad([](DluConfig* c) { c->max_abs_value = 0.0; });
  expect_bad([](DluConfig* c) { c->log_capacity = 20; });  // < 2N + 1 = 21
  // 2N + 1 past INT_MAX (fuzz_dlu_config's finding {"horizon": 1188000000}: a signed overflow, UBSan abort).
  expect_bad([](DluConfig* c) { c->horizon = 1188000000; });
  expect_bad([](DluConfig* c) {
    c->horizon = INT_MAX;
    c->log_capacity = INT_MAX;
  });
  expect_bad([](DluConfig* c) { c->sgd.eta0 = 0.0; });
  expect_bad([](DluConfig* c) { c->calibration.target_coverage = 1.0; });
  expect_bad([](DluConfig* c) { c->calibration.window = 0; });
  expect_bad([](DluConfig* c) { c->calibration.min_samples = 500; });
  expect_bad([](DluConfig* c) { c->calibration.k_max = 0.5; });
  expect_bad([](DluConfig* c) { c->validity_calibration.target_validity = 1.0; });
  expect_bad([](DluConfig* c) { c->validity_calibration.target_validity = 0.0; });
  expect_bad([](DluConfig* c) { c->validity_calibration.gamma = 0.0; });
  expect_bad([](DluConfig* c) { c->validity_calibration.gamma = NAN; });
  expect_bad([](DluConfig* c) { c->validity_calibration.k_min = 0.0; });
  expect_bad([](DluConfig* c) { c->validity_calibration.k_max = 0.1; });  // < k_min = 0.5
  expect_bad([](DluConfig* c) { c->validity_calibration.k_max = INFINITY; });
  EXPECT_NO_THROW(DluConfig{}.Validate());
}

TEST(DisturbanceLearningUnitTest, BoundRuleNamesRoundTrip) {
  for (BoundRule r : {BoundRule::kPaperK3, BoundRule::kWindowedCoverage, BoundRule::kCalibrated}) {
    BoundRule parsed = BoundRule::kPaperK3;
    EXPECT_TRUE(ParseBoundRule(BoundRuleName(r), &parsed));
    EXPECT_EQ(parsed, r);
  }
  BoundRule untouched = BoundRule::kCalibrated;
  EXPECT_FALSE(ParseBoundRule("paper_k3", &untouched));
  EXPECT_EQ(untouched, BoundRule::kCalibrated);
}

TEST(DisturbanceLearningUnitTest, ConstructorAndAccessorsThrowOnBadArguments) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6, 6), B = Eigen::MatrixXd::Zero(6, 3);
  DluConfig bad;
  bad.horizon = -1;
  EXPECT_THROW(DisturbanceLearningUnit(bad, A, B, Input::Zero()), std::invalid_argument);
  EXPECT_THROW(DisturbanceLearningUnit(DluConfig{}, Eigen::MatrixXd::Identity(3, 3), B,
                                       Input::Zero()),
               std::invalid_argument);
  EXPECT_THROW(DisturbanceLearningUnit(DluConfig{}, A, Eigen::MatrixXd::Zero(6, 6), Input::Zero()),
               std::invalid_argument);
  EXPECT_THROW(DisturbanceLearningUnit(DluConfig{}, A, B, Input(NAN, 0, 0)),
               std::invalid_argument);
  DisturbanceLearningUnit dlu(DluConfig{}, A, B, Input::Zero());
  EXPECT_THROW(dlu.k_sigma(0), std::invalid_argument);
  EXPECT_THROW(dlu.mean_model(1), std::invalid_argument);
  EXPECT_THROW(dlu.std_model(2), std::invalid_argument);
  EXPECT_THROW(dlu.feature_scaler(7), std::invalid_argument);
  EXPECT_THROW(dlu.validity_scale(0), std::invalid_argument);
  EXPECT_THROW(dlu.coverage().in_force.Share(6), std::invalid_argument);
  EXPECT_TRUE(std::isnan(dlu.coverage().in_force.Share()));
  EXPECT_STREQ(BoundsKindName(BoundsKind::WARMUP), "WARMUP");
}

}  // namespace
}  // namespace skyshield::learning
