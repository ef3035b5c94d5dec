// The disturbance predictor's logic without DDS: bounds for every valid state with its seq, identical to a bare
// DisturbanceLearningUnit fed the same (x_k, u_{k−1}); the applied input taken from the state; history resets on
// gaps and restarts; warm-up and learned kinds; restrictive mode; rejection of bad samples.
#include "disturbance_predictor/disturbance_predictor_core.h"

#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace skyshield::disturbance_predictor {
namespace {

constexpr int kHorizon = 3;
constexpr int kMinTraining = 5;

DisturbancePredictorConfig Config(bool restrictive = false) {
  DisturbancePredictorConfig c;
  c.drone_id = "cf1";
  c.dlu.horizon = kHorizon;
  c.dlu.min_training_samples = kMinTraining;
  c.dlu.restrictive = restrictive;
  return c;
}

/// A flight of the discrete linear model with known inputs and disturbances:
/// x_{k+1} = A_d x_k + B_d (u_k − u_hover) + w_k, w_k uniform in half the default envelope (seeded).
struct Flight {
  std::vector<loop::StateSample> states;
  std::vector<dynamics::Input> inputs;        // u_k, applied from k to k+1
  std::vector<dynamics::State> disturbances;  // w_k
};

Flight MakeFlight(int steps, uint64_t seed = 7) {
  const dynamics::QuadrotorParams params;
  const dynamics::DiscreteLinearModel m = dynamics::DiscretizeHoverModel(params, 0.02);
  const learning::DluConfig dlu;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5), tilt(-0.1, 0.1), thrust(-0.05, 0.05);
  Flight f;
  dynamics::State x;
  x << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  for (int k = 0; k < steps; ++k) {
    loop::StateSample s;
    s.drone_id = "cf1";
    s.seq = static_cast<uint64_t>(k);
    s.sim_time_s = 0.02 * static_cast<double>(k);
    s.x = x;
    if (k == 0) {
      s.applied_source = loop::CommandSource::kNone;
    } else {
      s.applied = f.inputs.back();
      s.applied_source = k % 4 == 0 ? loop::CommandSource::kBackup : loop::CommandSource::kPolicy;
    }
    f.states.push_back(s);
    const dynamics::Input u = params.HoverInput() + dynamics::Input(thrust(rng), tilt(rng), tilt(rng));
    dynamics::State w;
    for (int i = 0; i < 6; ++i) w(i) = unit(rng) * (dlu.worst_case_upper(i) - dlu.worst_case_lower(i)) * 0.5;
    f.inputs.push_back(u);
    f.disturbances.push_back(w);
    x = m.A_d * x + m.B_d * (u - params.HoverInput()) + w;
  }
  return f;
}

learning::DisturbanceLearningUnit ReferenceDlu(const DisturbancePredictorConfig& c) {
  const dynamics::DiscreteLinearModel m = dynamics::DiscretizeHoverModel(c.quadrotor, c.dt_s);
  return learning::DisturbanceLearningUnit(c.dlu, m.A_d, m.B_d, c.quadrotor.HoverInput());
}

void ExpectSameBounds(const loop::BoundsSample& got, const learning::DisturbanceBounds& want, uint64_t seq) {
  EXPECT_EQ(got.state_seq, seq);
  EXPECT_EQ(got.drone_id, "cf1");
  EXPECT_EQ(got.lower, want.lower) << seq;
  EXPECT_EQ(got.upper, want.upper) << seq;
  EXPECT_EQ(got.mean, want.mean) << seq;
  EXPECT_EQ(got.std_dev, want.std) << seq;
  EXPECT_EQ(got.kind, ToLoopKind(want.kind)) << seq;
}

TEST(DisturbancePredictorCore, PublishesTheDlusBoundsForEveryStateWithItsSeq) {
  const Flight flight = MakeFlight(80);
  DisturbancePredictorCore core(Config());
  learning::DisturbanceLearningUnit reference = ReferenceDlu(Config());
  for (size_t k = 0; k < flight.states.size(); ++k) {
    const auto bounds = core.OnState(flight.states[k]);
    ASSERT_TRUE(bounds.has_value()) << k;
    reference.Observe(flight.states[k].x, k == 0 ? dynamics::Input::Zero() : flight.inputs[k - 1]);
    ExpectSameBounds(*bounds, reference.PredictBounds(), k);
  }
  EXPECT_EQ(core.counters().bounds, 80u);
  EXPECT_GT(core.counters().learned, 0u);
  EXPECT_EQ(core.counters().learned + core.counters().warmup + core.counters().worst_case, 80u);
  EXPECT_EQ(core.rejections().total(), 0u);
  EXPECT_EQ(core.predict_time_us().total_count(), 80u);
}

TEST(DisturbancePredictorCore, MeasuresTheDisturbanceWithTheInputCarriedInTheState) {
  const Flight flight = MakeFlight(20);
  DisturbancePredictorCore core(Config());
  for (const loop::StateSample& s : flight.states) core.OnState(s);
  // The log holds w_k = x_{k+1} − (A_d x_k + B_d (u_k − u_hover)) computed from state(k+1).applied = u_k: it
  // recovers the flight's disturbances exactly (up to rounding), which no other input would.
  const learning::ExperienceLog& log = core.dlu().log();
  ASSERT_EQ(log.num_disturbances(), 19);
  for (int j = 0; j < 19; ++j) {
    const dynamics::State w = log.Disturbances(19).col(j);
    EXPECT_LT((w - flight.disturbances[j]).cwiseAbs().maxCoeff(), 1e-12) << j;
    const dynamics::Input u = log.Inputs(19).col(j);
    EXPECT_EQ(u, flight.inputs[j]) << j;
  }
  EXPECT_EQ(core.dlu().coverage().worst_case.steps, 19);
  EXPECT_EQ(core.dlu().coverage().worst_case.inside_all, 19);  // inside half the envelope by construction
}

TEST(DisturbancePredictorCore, WarmsUpThenLearns) {
  const Flight flight = MakeFlight(40);
  DisturbancePredictorCore core(Config());
  std::vector<loop::BoundsKind> kinds;
  for (const loop::StateSample& s : flight.states) kinds.push_back(core.OnState(s)->kind);
  // The first trainable sample exists after 2N+1 states; learned bounds after 2N + min_training_samples.
  const size_t first_learned = 2 * kHorizon + kMinTraining - 1;
  for (size_t k = 0; k < first_learned; ++k) EXPECT_EQ(kinds[k], loop::BoundsKind::kWarmup) << k;
  for (size_t k = first_learned; k < kinds.size(); ++k) EXPECT_EQ(kinds[k], loop::BoundsKind::kLearned) << k;
  EXPECT_EQ(core.counters().warmup, first_learned);
}

TEST(DisturbancePredictorCore, AGapResetsTheHistoryAndNothingIsMeasuredAcrossIt) {
  const Flight flight = MakeFlight(60);
  DisturbancePredictorCore core(Config());
  learning::DisturbanceLearningUnit reference = ReferenceDlu(Config());
  for (int k = 0; k < 30; ++k) {
    core.OnState(flight.states[k]);
    reference.Observe(flight.states[k].x, k == 0 ? dynamics::Input::Zero() : flight.inputs[k - 1]);
  }
  ASSERT_EQ(core.dlu().log().total_disturbances(), 29);
  // States 30 and 31 are lost; 32 starts a new history: x_31 is unknown, so w_31 cannot be measured.
  reference.ResetHistory();
  for (int k = 32; k < 40; ++k) {
    const auto bounds = core.OnState(flight.states[k]);
    ASSERT_TRUE(bounds.has_value());
    reference.Observe(flight.states[k].x, flight.inputs[k - 1]);
    ExpectSameBounds(*bounds, reference.PredictBounds(), static_cast<uint64_t>(k));
    // Until N+1 states of the new history are in, the model's features are stale: worst case.
    EXPECT_EQ(bounds->kind, k < 32 + kHorizon ? loop::BoundsKind::kWorstCase : loop::BoundsKind::kLearned) << k;
  }
  EXPECT_EQ(core.counters().gaps, 1u);
  EXPECT_EQ(core.dlu().statistics().history_resets, 1);
  EXPECT_EQ(core.dlu().log().total_disturbances(), 29 + 7);
  EXPECT_EQ(core.rejections().total(), 0u);
}

TEST(DisturbancePredictorCore, AStateWithoutAnAppliedInputStartsANewHistory) {
  const Flight flight = MakeFlight(20);
  DisturbancePredictorCore core(Config());
  for (int k = 0; k < 15; ++k) core.OnState(flight.states[k]);
  EXPECT_EQ(core.counters().restarts, 0u);  // state 0 has no input either, but there was no history
  loop::StateSample restarted = flight.states[15];
  restarted.applied_source = loop::CommandSource::kNone;  // e.g. the gateway restarted
  ASSERT_TRUE(core.OnState(restarted).has_value());
  EXPECT_EQ(core.counters().restarts, 1u);
  EXPECT_EQ(core.counters().gaps, 0u);
  EXPECT_EQ(core.dlu().log().num_states(), 1);
  EXPECT_EQ(core.dlu().log().total_disturbances(), 14);
  core.OnState(flight.states[16]);
  EXPECT_EQ(core.dlu().log().total_disturbances(), 15);
}

TEST(DisturbancePredictorCore, RestrictiveModeAlwaysPublishesTheWorstCase) {
  const Flight flight = MakeFlight(60);
  const DisturbancePredictorConfig config = Config(/*restrictive=*/true);
  DisturbancePredictorCore core(config);
  for (const loop::StateSample& s : flight.states) {
    const auto bounds = core.OnState(s);
    ASSERT_TRUE(bounds.has_value());
    EXPECT_EQ(bounds->kind, loop::BoundsKind::kWorstCase);
    EXPECT_EQ(bounds->lower, config.dlu.worst_case_lower);
    EXPECT_EQ(bounds->upper, config.dlu.worst_case_upper);
  }
  EXPECT_EQ(core.counters().worst_case, 60u);
  EXPECT_EQ(core.counters().learned + core.counters().warmup, 0u);
  EXPECT_EQ(core.dlu().coverage().in_force.steps, 59);  // still measured, for the report
}

TEST(DisturbancePredictorCore, FixedBoxModePublishesTheFixedBoxEveryStepAndStillLearns) {
  const Flight flight = MakeFlight(60);
  DisturbancePredictorConfig config = Config();
  sim::DisturbanceEnvelope box;
  box.upper = 0.5 * config.dlu.worst_case_upper;
  box.lower = 0.5 * config.dlu.worst_case_lower;
  config.fixed_box = box;
  DisturbancePredictorCore core(config);
  for (size_t k = 0; k < flight.states.size(); ++k) {
    loop::StateSample s = flight.states[k];
    if (k == 30) s.applied_source = loop::CommandSource::kNone;  // a restart: the box is state-independent
    const auto bounds = core.OnState(s);
    ASSERT_TRUE(bounds.has_value());
    EXPECT_EQ(bounds->kind, loop::BoundsKind::kFixedBox) << k;
    EXPECT_EQ(bounds->lower, box.lower);
    EXPECT_EQ(bounds->upper, box.upper);
  }
  EXPECT_EQ(core.counters().fixed_box, 60u);
  EXPECT_EQ(core.counters().learned + core.counters().warmup + core.counters().worst_case, 0u);
  EXPECT_GT(core.dlu().coverage().in_force.steps, 0);

  config.fixed_box->upper(4) = 2.0 * config.dlu.worst_case_upper(4);  // outside the envelope
  EXPECT_THROW(config.Validate(), std::invalid_argument);
  config.fixed_box->upper(4) = config.fixed_box->lower(4) - 1e-3;  // lower > upper
  EXPECT_THROW(config.Validate(), std::invalid_argument);
}

TEST(DisturbancePredictorCore, RejectsAndCountsBadStates) {
  const Flight flight = MakeFlight(10);
  DisturbancePredictorCore core(Config());
  for (int k = 0; k < 5; ++k) core.OnState(flight.states[k]);
  const auto observations = core.dlu().statistics().observations;

  loop::StateSample wrong_drone = flight.states[5];
  wrong_drone.drone_id = "cf2";
  EXPECT_FALSE(core.OnState(wrong_drone).has_value());
  loop::StateSample nan = flight.states[5];
  nan.x(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(core.OnState(nan).has_value());
  loop::StateSample bad_input = flight.states[5];
  bad_input.applied(2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(core.OnState(bad_input).has_value());
  loop::StateSample far = flight.states[5];
  far.x(0) = 5000.0;  // m: implausible
  EXPECT_FALSE(core.OnState(far).has_value());
  EXPECT_FALSE(core.OnState(flight.states[4]).has_value());  // repeated
  EXPECT_FALSE(core.OnState(flight.states[2]).has_value());  // stale
  EXPECT_EQ(core.rejections().count("state"), 6u);
  EXPECT_EQ(core.dlu().statistics().observations, observations);
  EXPECT_EQ(core.counters().states, 5u);
  EXPECT_EQ(core.counters().bounds, 5u);

  // The genuine state 5 still follows 4 without a gap.
  ASSERT_TRUE(core.OnState(flight.states[5]).has_value());
  EXPECT_EQ(core.counters().gaps, 0u);
}

TEST(DisturbancePredictorCore, AStateTheDluRefusesResetsTheHistoryAndGivesTheEnvelope) {
  DisturbancePredictorConfig config = Config();
  config.dlu.max_abs_value = 5.0;  // tighter than the sample limits
  const Flight flight = MakeFlight(10);
  DisturbancePredictorCore core(config);
  for (int k = 0; k < 4; ++k) core.OnState(flight.states[k]);
  loop::StateSample odd = flight.states[4];
  odd.x(1) = 10.0;  // m: a valid sample, but beyond max_abs_value
  const auto bounds = core.OnState(odd);
  ASSERT_TRUE(bounds.has_value());
  EXPECT_NE(bounds->kind, loop::BoundsKind::kLearned);
  EXPECT_EQ(bounds->lower, config.dlu.worst_case_lower);
  EXPECT_EQ(bounds->upper, config.dlu.worst_case_upper);
  EXPECT_EQ(core.counters().observe_failures, 1u);
  EXPECT_EQ(core.rejections().count("state"), 1u);
  EXPECT_EQ(core.dlu().log().num_states(), 0);
  core.OnState(flight.states[5]);  // starts a new history: nothing measured from x_3 to x_5
  EXPECT_EQ(core.dlu().log().total_disturbances(), 3);
  EXPECT_EQ(core.dlu().log().num_states(), 1);
}

TEST(DisturbancePredictorCore, MapsEveryKind) {
  EXPECT_EQ(ToLoopKind(learning::BoundsKind::LEARNED), loop::BoundsKind::kLearned);
  EXPECT_EQ(ToLoopKind(learning::BoundsKind::WORST_CASE), loop::BoundsKind::kWorstCase);
  EXPECT_EQ(ToLoopKind(learning::BoundsKind::WARMUP), loop::BoundsKind::kWarmup);
}

TEST(DisturbancePredictorConfig, ValidateRejectsEachBadValue) {
  EXPECT_NO_THROW(Config().Validate());
  auto with = [](auto change) {
    DisturbancePredictorConfig c = Config();
    change(c);
    return c;
  };
  EXPECT_THROW(with([](DisturbancePredictorConfig& c) { c.quadrotor.thrust_max_n = 0.1; }).Validate(),
               std::invalid_argument);
  EXPECT_THROW(with([](DisturbancePredictorConfig& c) { c.dlu.horizon = 0; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](DisturbancePredictorConfig& c) { c.dt_s = 1.5; }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](DisturbancePredictorConfig& c) { c.drone_id.clear(); }).Validate(), std::invalid_argument);
  EXPECT_THROW(with([](DisturbancePredictorConfig& c) { c.dlu.worst_case_upper(4) = 500.0; }).Validate(),
               std::invalid_argument);
  EXPECT_THROW(DisturbancePredictorCore(with([](DisturbancePredictorConfig& c) { c.dt_s = 0.0; })),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::disturbance_predictor
