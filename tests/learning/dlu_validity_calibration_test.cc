// The DLU's CALIBRATED bound rule (adaptive conformal k aimed at verdict validity, DESIGN §4) on the synthetic
// flight: it scores exactly the N-step windows of its own LEARNED boxes, holds the per-dimension window miss rate
// at α to the guarantee's bound, never leaves the envelope, and rejects non-finite input untouched.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "learning/disturbance_learning_unit.h"
#include "learning/window_validity.h"
#include "synthetic_flight.h"

namespace skyshield::learning {
namespace {

using testing::SetSyntheticEnvelope;
using testing::SimulateSyntheticFlight;
using testing::SyntheticFlight;

DluConfig Config(BoundRule rule) {
  DluConfig cfg;
  SetSyntheticEnvelope(&cfg);
  cfg.bound_rule = rule;
  return cfg;
}

/// Flies the DLU over `f` and scores every LEARNED box it published against the true w of the next N steps
/// (the synthetic model is exact, so the measured w is the true one).
struct ScoredFlight {
  std::array<std::int64_t, kStateSize> window_misses{};
  std::int64_t windows = 0;
  bool inside_envelope = true;
};

ScoredFlight Fly(DisturbanceLearningUnit* dlu, const SyntheticFlight& f) {
  const DluConfig& cfg = dlu->config();
  WindowValidityTracker tracker(cfg.horizon);
  ScoredFlight out;
  for (size_t t = 0; t < f.states.size(); ++t) {
    dlu->Observe(f.states[t], f.inputs[t > 0 ? t - 1 : 0]);
    const DisturbanceBounds b = dlu->PredictBounds();
    out.inside_envelope = out.inside_envelope && (b.lower.array() >= cfg.worst_case_lower.array()).all() &&
                          (b.upper.array() <= cfg.worst_case_upper.array()).all() && (b.lower.array() <= b.upper.array()).all();
    if (b.kind == BoundsKind::LEARNED) tracker.Open(t, b.lower, b.upper);
    // Only the windows the DLU can close within the flight (the last w it measures is w_{T−2}).
    if (t + 1 < f.states.size()) {
      for (const WindowOutcome& o : tracker.Observe(f.disturbances[t])) {
        ++out.windows;
        for (int i = 0; i < kStateSize; ++i) out.window_misses[i] += o.missed[i] ? 1 : 0;
      }
    }
  }
  return out;
}

TEST(DluValidityCalibrationTest, HoldsTheWindowMissTargetPerDimension) {
  const SyntheticFlight f = SimulateSyntheticFlight(20000, 8);
  const DluConfig cfg = Config(BoundRule::kCalibrated);
  DisturbanceLearningUnit calibrated(cfg, f.model.A_d, f.model.B_d, f.model.u_hover);
  DisturbanceLearningUnit paper(Config(BoundRule::kPaperK3), f.model.A_d, f.model.B_d, f.model.u_hover);
  const ScoredFlight c = Fly(&calibrated, f), p = Fly(&paper, f);
  ASSERT_EQ(calibrated.statistics().model_failures, 0);
  EXPECT_TRUE(c.inside_envelope);
  EXPECT_TRUE(p.inside_envelope);
  const double alpha = cfg.PerDimensionWindowMissTarget();
  EXPECT_NEAR(alpha, 0.01 / 3.0, 1e-15);
  const ValidityCalibrationConfig& v = cfg.validity_calibration;
  for (int i : cfg.learned_dimensions) {
    const AdaptiveConformalScale& scale = calibrated.validity_scale(i);
    // The DLU scored exactly the windows of its own LEARNED boxes, with the same outcomes.
    EXPECT_EQ(scale.updates(), c.windows) << kStateNames[i];
    EXPECT_EQ(scale.misses(), c.window_misses[i]) << kStateNames[i];
    const double rate = static_cast<double>(c.window_misses[i]) / static_cast<double>(c.windows);
    const double paper_rate = static_cast<double>(p.window_misses[i]) / static_cast<double>(p.windows);
    RecordProperty(std::string("calibrated_window_miss_rate_") + kStateNames[i], std::to_string(rate));
    RecordProperty(std::string("paper_k3_window_miss_rate_") + kStateNames[i], std::to_string(paper_rate));
    RecordProperty(std::string("calibrated_k_") + kStateNames[i], std::to_string(scale.k()));
    // The guarantee: |rate − α| <= (k_max − k_min)/(γ T); unclamped, rate − α = (k_T − k_0)/(γ T) exactly.
    EXPECT_NEAR(rate, alpha, (v.k_max - v.k_min) / (v.gamma * static_cast<double>(c.windows))) << kStateNames[i];
    EXPECT_NEAR(rate, alpha + (scale.k() - cfg.k_sigma) / (v.gamma * static_cast<double>(c.windows)), 1e-12)
        << kStateNames[i];
    EXPECT_GT(scale.k(), cfg.k_sigma) << kStateNames[i];  // 3σ̂ misses far more than α of the windows
    EXPECT_DOUBLE_EQ(calibrated.k_sigma(i), scale.k());
    EXPECT_GT(paper_rate, 2.0 * rate) << kStateNames[i];
  }
  EXPECT_EQ(paper.k_sigma(4), 3.0);
}

TEST(DluValidityCalibrationTest, NonFiniteInputIsRejectedAndLeavesKUntouched) {
  const SyntheticFlight f = SimulateSyntheticFlight(600, 3);
  DisturbanceLearningUnit dlu(Config(BoundRule::kCalibrated), f.model.A_d, f.model.B_d, f.model.u_hover);
  for (size_t t = 0; t < f.states.size(); ++t) dlu.Observe(f.states[t], f.inputs[t > 0 ? t - 1 : 0]);
  const double k = dlu.k_sigma(4);
  const std::int64_t updates = dlu.validity_scale(4).updates();
  ASSERT_GT(updates, 0);
  State x = f.states.back();
  x(4) = NAN;
  EXPECT_THROW(dlu.Observe(x, f.inputs.back()), std::invalid_argument);
  EXPECT_THROW(dlu.Observe(f.states.back(), Input(INFINITY, 0, 0)), std::invalid_argument);
  EXPECT_EQ(dlu.k_sigma(4), k);
  EXPECT_EQ(dlu.validity_scale(4).updates(), updates);
}

TEST(DluValidityCalibrationTest, AGapLeavesTheOpenWindowsUnscored) {
  const SyntheticFlight f = SimulateSyntheticFlight(600, 3);
  DisturbanceLearningUnit dlu(Config(BoundRule::kCalibrated), f.model.A_d, f.model.B_d, f.model.u_hover);
  for (size_t t = 0; t < 400; ++t) dlu.Observe(f.states[t], f.inputs[t > 0 ? t - 1 : 0]);
  const std::int64_t before = dlu.validity_scale(3).updates();
  dlu.ResetHistory();
  // The next N + 1 states give stale (WORST_CASE) bounds, and the N windows open at the gap are never scored:
  // the first window scored after the gap is the box of state 400 + N, closed N steps later.
  const int N = dlu.config().horizon;
  for (size_t t = 400; t < 400 + 2 * static_cast<size_t>(N); ++t) dlu.Observe(f.states[t], f.inputs[t - 1]);
  EXPECT_EQ(dlu.validity_scale(3).updates(), before);
  dlu.Observe(f.states[400 + 2 * N], f.inputs[400 + 2 * N - 1]);
  EXPECT_EQ(dlu.validity_scale(3).updates(), before + 1);
}

}  // namespace
}  // namespace skyshield::learning
