#include "sim/closed_loop_flight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/scenario_loader.h"

namespace skyshield::sim {
namespace {

const std::string kScenarios = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/";

config::Scenario Load(const std::string& name) {
  return config::LoadScenarioFile(kScenarios + name);
}

TEST(ClosedLoopFlightTest, LqrTracksThePlanWithZeroDisturbance) {
  config::Scenario s = Load("canyon_small.textproto");
  FlightSetup setup = s.MakeFlightSetup();
  setup.sim.field.wall_mean_accel_mps2 = 0.0;
  setup.sim.field.calm_turbulence_std_mps2.setZero();
  setup.sim.field.wall_turbulence_std_mps2.setZero();
  setup.sim.field.ground_effect = false;
  setup.sim.drone.mocap_noise_std_m = 0.0;
  std::vector<double> error_before_change;
  dynamics::State last_goal = dynamics::State::Zero();
  double last_error = 0.0;
  const FlightSummary summary = FlyWithLqr(setup, 1, [&](const FlightStepRecord& r) {
    if (r.plan.goal_changed && r.plan.plan_index >= 2) error_before_change.push_back(last_error);
    last_goal = r.plan.goal;
    last_error = (r.true_state.head<3>() - r.plan.goal.head<3>()).norm();
  });
  EXPECT_TRUE(summary.completed);
  EXPECT_FALSE(summary.collided);
  EXPECT_FALSE(summary.timed_out);
  EXPECT_EQ(summary.plan_index, summary.plan_length - 1);
  // Every traverse goal was reached and held: within 2 cm (the plan's 7.5 cm rule, with only the
  // attitude lag unmodelled) when the next one was issued.
  ASSERT_EQ(static_cast<int>(error_before_change.size()), summary.plan_length - 2);
  for (double e : error_before_change) EXPECT_LT(e, 0.02);
  // The RMS includes the transients after each 0.2 m / 0.1 m goal step (0.5 s dwell).
  EXPECT_LT(summary.tracking_error_rms_m, 0.1);
  // Without air and noise the measured disturbance is the attitude lag and nonlinearity only.
  EXPECT_LT(summary.open_space.true_accel_rms_mps2.norm(), 1e-12);
  EXPECT_EQ(summary.envelope_check.outside_steps(), 0);
}

TEST(ClosedLoopFlightTest, LqrAloneCompletesTheFullCanyonWithoutCollision) {
  const config::Scenario s = Load("canyon.textproto");
  for (std::uint64_t seed : {1, 2, 3}) {
    const FlightSummary summary = FlyWithLqr(s.MakeFlightSetup(), seed);
    EXPECT_TRUE(summary.completed) << seed;
    EXPECT_FALSE(summary.collided) << seed;
    EXPECT_GT(summary.min_clearance_m, 0.01) << seed;  // at least 1 cm to the walls
    EXPECT_EQ(summary.plan_length, 30);
    // Paper-like duration: 28 goals at one per 10 s, take-off and landing: about 5 minutes.
    EXPECT_GT(summary.duration_s, 280.0) << seed;
    EXPECT_LT(summary.duration_s, 330.0) << seed;
    EXPECT_GT(summary.narrow_part.steps, 1000) << seed;
  }
}

TEST(ClosedLoopFlightTest, LqrAloneCompletesTheSmallCanyonOverManySeeds) {
  const config::Scenario s = Load("canyon_small.textproto");
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const FlightSummary summary = FlyWithLqr(s.MakeFlightSetup(), seed);
    EXPECT_TRUE(summary.completed) << seed;
    EXPECT_FALSE(summary.collided) << seed;
    EXPECT_LT(summary.duration_s, 60.0) << seed;
  }
}

TEST(ClosedLoopFlightTest, NarrowPartIsRougherThanOpenSpaceAsMeasured) {
  // The stated factor in flight (README "Simulated world"): the true air acceleration is >= 3× stronger in the
  // narrow part than before the canyon; the measured per-step disturbance (Kalman estimate, 6-D model) about
  // 1.8× (seed 4: 1.78 in x, 1.75 in y), diluted by the attitude lag's transients, which are the same in both.
  const config::Scenario s = Load("canyon.textproto");
  const FlightSummary summary = FlyWithLqr(s.MakeFlightSetup(), 4);
  const RegionDisturbance& open = summary.open_space;
  const RegionDisturbance& narrow = summary.narrow_part;
  ASSERT_GT(open.steps, 1000);
  ASSERT_GT(narrow.steps, 1000);
  EXPECT_GT(narrow.true_accel_rms_mps2(0) / open.true_accel_rms_mps2(0), 3.0);
  EXPECT_GT(narrow.true_accel_rms_mps2(1) / open.true_accel_rms_mps2(1), 3.0);
  EXPECT_GT(narrow.measured_w_velocity_rms(0) / open.measured_w_velocity_rms(0), 1.5);
  EXPECT_GT(narrow.measured_w_velocity_rms(1) / open.measured_w_velocity_rms(1), 1.5);
  // Calm air: a few mm/s per step; narrow part: about a centimetre per second per step.
  EXPECT_LT(open.measured_w_velocity_rms(0), 0.008);
  EXPECT_GT(narrow.measured_w_velocity_rms(0), 0.009);
}

TEST(ClosedLoopFlightTest, HeldOutFlightsStayInsideTheScenariosWorstCaseEnvelope) {
  // DESIGN §6: a flight whose measured w_t leaves the worst-case envelope is a finding. The
  // envelope of each shipped scenario was calibrated on seeds 1000 …; these flights use other
  // seeds.
  for (const char* name : {"canyon.textproto", "canyon_small.textproto"}) {
    const config::Scenario s = Load(name);
    for (std::uint64_t seed = 1; seed <= (std::string(name) == "canyon.textproto" ? 5u : 20u);
         ++seed) {
      const FlightSummary summary = FlyWithLqr(s.MakeFlightSetup(), seed);
      const EnvelopeCheck& check = summary.envelope_check;
      EXPECT_GT(check.steps(), 500);
      EXPECT_EQ(check.outside_steps(), 0)
          << name << " seed " << seed << ": " << check.OutsideFraction() << " of the steps outside";
    }
  }
}

// Re-running the calibration recorded in a scenario file gives the file's envelope (README
// "Worst-case envelope" says how to regenerate it).
void ExpectCalibrationRegenerates(const config::Scenario& s) {
  const EnvelopeCalibration c = CalibrateEnvelope(
      s.MakeFlightSetup(), s.envelope_provenance.calibration_seeds, s.envelope_provenance.margin);
  EXPECT_EQ(c.failed_flights, 0);
  // The file stores 10 significant digits.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.envelope.upper(i), s.worst_case_envelope.upper(i),
                1e-9 * std::abs(c.envelope.upper(i)))
        << i;
    EXPECT_NEAR(c.envelope.lower(i), s.worst_case_envelope.lower(i),
                1e-9 * std::abs(c.envelope.lower(i)))
        << i;
  }
  EXPECT_EQ(c.envelope.upper, -c.envelope.lower);
  EXPECT_LT((c.envelope.upper - c.margin * c.largest_abs_w).norm(), 1e-15);
  EXPECT_GT(c.samples, 1000);
}

TEST(ClosedLoopFlightTest, CalibrationRegeneratesTheStoredEnvelopes) {
  for (const char* name : {"canyon.textproto", "canyon_small.textproto"}) {
    SCOPED_TRACE(name);
    ExpectCalibrationRegenerates(Load(name));
  }
  const config::Scenario s = Load("canyon_small.textproto");
  EXPECT_THROW(CalibrateEnvelope(s.MakeFlightSetup(), {}, 1.25), std::invalid_argument);
  EXPECT_THROW(CalibrateEnvelope(s.MakeFlightSetup(), {1}, 0.5), std::invalid_argument);
}

TEST(ClosedLoopFlightTest, DeterministicPerSeed) {
  const config::Scenario s = Load("canyon_small.textproto");
  const FlightSummary a = FlyWithLqr(s.MakeFlightSetup(), 7);
  const FlightSummary b = FlyWithLqr(s.MakeFlightSetup(), 7);
  const FlightSummary c = FlyWithLqr(s.MakeFlightSetup(), 8);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_EQ(a.tracking_error_rms_m, b.tracking_error_rms_m);
  EXPECT_NE(a.tracking_error_rms_m, c.tracking_error_rms_m);
}

TEST(ClosedLoopFlightTest, ACollisionStopsTheFlightAndIsReported) {
  const config::Scenario s = Load("canyon_small.textproto");
  const control::LqrBackupController lqr(
      dynamics::DiscretizeHoverModel(s.quadrotor, s.control_period_s), s.quadrotor, s.lqr);
  // The LQR, but steering for x = +0.2 m inside the canyon: into the right wall.
  const Controller steer_into_wall = [&](const Measurement& m, const mission::PlanStep& p) {
    dynamics::State goal = p.goal;
    if (m.state(1) > 1.3) goal(0) = 0.2;
    return lqr.Command(m.state, goal);
  };
  int records = 0;
  const FlightSummary summary = FlyClosedLoop(s.MakeFlightSetup(), 1, steer_into_wall,
                                              [&](const FlightStepRecord&) { ++records; });
  EXPECT_TRUE(summary.collided);
  EXPECT_FALSE(summary.completed);
  EXPECT_EQ(summary.collision, CollisionKind::kWall);
  EXPECT_EQ(summary.collision_wall.rfind("right_", 0), 0u) << summary.collision_wall;
  EXPECT_LE(summary.min_clearance_m, 0.0);
  EXPECT_EQ(records, summary.steps);
}

TEST(ClosedLoopFlightTest, AGoalThatIsNeverReachedTimesOut) {
  const config::Scenario s = Load("canyon_small.textproto");
  const Controller stay_on_the_floor = [](const Measurement&, const mission::PlanStep&) {
    return dynamics::Input(0.0, 0.0, 0.0);
  };
  const FlightSummary summary = FlyClosedLoop(s.MakeFlightSetup(), 1, stay_on_the_floor);
  EXPECT_TRUE(summary.timed_out);
  EXPECT_FALSE(summary.completed);
  EXPECT_FALSE(summary.collided);
  EXPECT_NEAR(summary.duration_s, s.flight_plan.goal_timeout_s, 0.05);
  // Steps on the floor are not airborne disturbance samples.
  EXPECT_EQ(summary.envelope_check.steps(), 0);
}

TEST(ClosedLoopFlightTest, ThrowsOnANonFiniteCommandOrAnInvalidSetup) {
  const config::Scenario s = Load("canyon_small.textproto");
  const Controller broken = [](const Measurement&, const mission::PlanStep&) {
    return dynamics::Input(std::nan(""), 0.0, 0.0);
  };
  EXPECT_THROW(FlyClosedLoop(s.MakeFlightSetup(), 1, broken), std::invalid_argument);
  FlightSetup bad = s.MakeFlightSetup();
  bad.max_duration_s = 0.0;
  EXPECT_THROW(FlyWithLqr(bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::sim
