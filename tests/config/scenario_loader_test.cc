#include "config/scenario_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "util/input_error.h"

namespace skyshield::config {
namespace {

const std::string kScenarios = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/";

// A minimal valid scenario: everything else takes its default.
const char* const kMinimal = R"text(
name: "minimal"
mode: SHIELD_MODE_LEARNED
world {
  walls {
    name: "block"
    polygon_xy { x: 1 y: 1 } polygon_xy { x: 2 y: 1 } polygon_xy { x: 2 y: 2 } polygon_xy { x: 1 y: 2 }
    z_max_m: 1
  }
}
worst_case_envelope {
  lower: [-0.003, -0.003, -0.003, -0.05, -0.05, -0.05]
  upper: [0.003, 0.003, 0.003, 0.05, 0.05, 0.05]
}
)text";

// kMinimal with `from` replaced by `to` (which must occur).
std::string Edit(const std::string& from, const std::string& to) {
  std::string text = kMinimal;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// kMinimal with `extra` appended at the top level.
std::string With(const std::string& extra) { return std::string(kMinimal) + extra + "\n"; }

// Expects util::InputError naming exactly `field`, with `problem` in the message.
void ExpectFieldError(const std::string& text, const std::string& field,
                      const std::string& problem) {
  try {
    ParseScenario(text, "test.textproto");
    ADD_FAILURE() << "no error; expected one at " << field;
  } catch (const util::InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong error type: " << e.what();
  }
}

void ExpectSyntaxError(const std::string& text, int line, const std::string& problem) {
  try {
    ParseScenario(text, "test.textproto");
    ADD_FAILURE() << "no error; expected a syntax error at line " << line;
  } catch (const ScenarioSyntaxError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_GT(e.column(), 0) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("test.textproto:" + std::to_string(line) + ":", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong error type: " << e.what();
  }
}

TEST(ShieldModeTest, NamesRoundTripAndOthersAreRefused) {
  for (ShieldMode mode : {ShieldMode::kRestrictive, ShieldMode::kLearned, ShieldMode::kFixedBox, ShieldMode::kLearnedCalibrated}) {
    EXPECT_EQ(ParseShieldMode(ShieldModeName(mode)), mode);
  }
  EXPECT_EQ(ShieldModeNames(), (std::vector<std::string>{"restrictive", "learned", "fixed_box", "learned_calibrated"}));
  EXPECT_STREQ(ShieldModeName(ShieldMode::kLearnedCalibrated), "learned_calibrated");
  EXPECT_STREQ(ShieldModeLabel(ShieldMode::kLearnedCalibrated), "learned, calibrated");
  EXPECT_STREQ(ShieldModeLabel(ShieldMode::kFixedBox), "fixed box");
  EXPECT_TRUE(IsLearnedMode(ShieldMode::kLearned));
  EXPECT_TRUE(IsLearnedMode(ShieldMode::kLearnedCalibrated));
  EXPECT_FALSE(IsLearnedMode(ShieldMode::kFixedBox));
  EXPECT_FALSE(IsLearnedMode(ShieldMode::kRestrictive));
  EXPECT_FALSE(ParseShieldMode("learned-calibrated").has_value());
  EXPECT_STREQ(ShieldModeName(ShieldMode::kRestrictive), "restrictive");
  EXPECT_FALSE(ParseShieldMode("Learned").has_value());
  EXPECT_FALSE(ParseShieldMode("").has_value());
  EXPECT_FALSE(ParseShieldMode("SHIELD_MODE_LEARNED").has_value());
  EXPECT_STREQ(ShieldModeName(ShieldMode::kFixedBox), "fixed_box");
  EXPECT_FALSE(ParseShieldMode("fixed-box").has_value());
}

TEST(ScenarioLoaderTest, ShippedScenariosLoadAndAreConsistent) {
  for (const char* file : {"canyon.textproto", "canyon_small.textproto"}) {
    const Scenario s = LoadScenarioFile(kScenarios + file);
    EXPECT_EQ(s.mode, ShieldMode::kLearned) << file;
    // One set of walls for the simulation and the shield.
    ASSERT_EQ(s.sim.world.walls().size(), 6u);
    EXPECT_EQ(s.shield.obstacles.size(), 6u);
    EXPECT_EQ(s.sim.world.wall_groups().size(), 2u);
    EXPECT_EQ(s.shield.footprint_half_extents_m, s.sim.drone.footprint_half_extents_m);
    EXPECT_EQ(s.shield.deviation_input_box.lower(), s.quadrotor.DeviationInputLower());
    EXPECT_EQ(s.shield.deviation_input_box.upper(), s.quadrotor.DeviationInputUpper());
    EXPECT_EQ(s.shield.horizon_steps, 10);
    EXPECT_EQ(s.dlu.horizon, s.shield.horizon_steps);
    EXPECT_EQ(s.dlu.worst_case_lower, s.worst_case_envelope.lower);
    EXPECT_EQ(s.dlu.worst_case_upper, s.worst_case_envelope.upper);
    EXPECT_FALSE(s.dlu.restrictive);
    EXPECT_TRUE(s.DluConfigFor(ShieldMode::kRestrictive).restrictive);
    EXPECT_EQ(s.policy.policy.action_center, s.quadrotor.HoverInput());
    EXPECT_EQ(s.policy.policy.init_seed, s.seeds.policy_init);
    EXPECT_EQ(s.policy.sampling_seed, s.seeds.policy_sampling);
    EXPECT_EQ(s.sim.quadrotor.mass_kg, s.quadrotor.mass_kg);
    EXPECT_EQ(s.sim.control_period_s, 0.02);
    // The default experiment: four modes, paired seeds.
    EXPECT_EQ(s.experiment.modes, (std::vector<ShieldMode>{ShieldMode::kRestrictive, ShieldMode::kFixedBox, ShieldMode::kLearned,
                                                          ShieldMode::kLearnedCalibrated}))
        << file;
    // The shipped rule is the paper's; only the calibrated mode changes it.
    EXPECT_EQ(s.dlu.bound_rule, learning::BoundRule::kPaperK3) << file;
    EXPECT_EQ(s.DluConfigFor(ShieldMode::kLearned).bound_rule, learning::BoundRule::kPaperK3) << file;
    EXPECT_EQ(s.DluConfigFor(ShieldMode::kLearnedCalibrated).bound_rule, learning::BoundRule::kCalibrated) << file;
    EXPECT_FALSE(s.DluConfigFor(ShieldMode::kLearnedCalibrated).restrictive) << file;
    EXPECT_TRUE(s.has_worst_case_envelope);
    EXPECT_GE(s.envelope_provenance.calibration_seeds.size(), 10u);
    EXPECT_NO_THROW(s.MakeFlightSetup().Validate());
  }
  const Scenario full = LoadScenarioFile(kScenarios + "canyon.textproto");
  EXPECT_EQ(full.flight_plan.TraverseGoalsY().size(), 28u);  // the paper's plan
  EXPECT_EQ(full.flight_plan.min_goal_dwell_s, 10.0);
  EXPECT_EQ(full.experiment.flights_per_mode, 5);
}

TEST(ScenarioLoaderTest, AbsentFieldsTakeTheLibraryDefaults) {
  const Scenario s = ParseScenario(kMinimal, "minimal");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.quadrotor.mass_kg, dynamics::QuadrotorParams{}.mass_kg);
  EXPECT_EQ(s.lqr.q_diag, control::LqrWeights::Default(s.quadrotor).q_diag);
  EXPECT_EQ(s.dlu.k_sigma, learning::DluConfig{}.k_sigma);
  EXPECT_EQ(s.policy.policy.hidden_sizes, (std::vector<int>{64, 64}));
  EXPECT_EQ(s.sim.drone.substeps_per_period, 10);
  EXPECT_EQ(s.flight_plan.landing_altitude_m, 0.03);  // the rest height: floor + footprint z
  EXPECT_EQ(s.envelope_provenance.margin, 1.25);
  EXPECT_EQ(s.seeds.simulation, 1u);
  EXPECT_EQ(s.shield.recovery_sets, shield::RecoverySets::kOpenLoop);
  EXPECT_EQ(
      ParseScenario(Edit("SHIELD_MODE_LEARNED", "SHIELD_MODE_RESTRICTIVE"), "m").dlu.restrictive,
      true);
}

TEST(ScenarioLoaderTest, RecoverySetsAreParsedAndUnknownOnesRefused) {
  EXPECT_EQ(ParseScenario(With("shield { recovery: RECOVERY_SETS_FEEDBACK }"), "f").shield.recovery_sets,
            shield::RecoverySets::kFeedback);
  EXPECT_EQ(ParseScenario(With("shield { recovery: RECOVERY_SETS_OPEN_LOOP }"), "o").shield.recovery_sets,
            shield::RecoverySets::kOpenLoop);
  ExpectFieldError(With("shield { recovery: 7 }"), "shield.recovery", "unknown recovery sets 7");
  ExpectSyntaxError(With("shield { recovery: FEEDBACK }"), 15, "FEEDBACK");
}

TEST(ScenarioLoaderTest, TheStateEstimatorFollowsTheSensorsAndTheFieldUnlessSet) {
  const Scenario d = ParseScenario(With("simulation { mocap_noise_std_m: 0.0005 attitude_noise_std_rad: 0.002 }"), "d");
  EXPECT_EQ(d.sim.estimator.kind, estimation::EstimatorKind::kKalman);
  EXPECT_EQ(d.sim.estimator.position_noise_std_m, 0.0005);
  EXPECT_EQ(d.sim.estimator.attitude_noise_std_rad, 0.002);
  EXPECT_EQ(d.sim.estimator.attitude_time_constant_s, d.sim.drone.attitude_time_constant_s);
  EXPECT_EQ(d.sim.estimator.air_correlation_time_s, d.sim.field.turbulence_correlation_time_s);
  EXPECT_EQ(d.sim.estimator.white_accel_std_mps2, 0.1);
  // The sample period is the motion capture's: 10 substeps at 50 Hz, a sample every 2.
  EXPECT_NEAR(d.sim.estimator.sample_period_s, 0.004, 1e-15);
  const Scenario a = ParseScenario(
      With("state_estimator { kind: ALPHA_BETA attitude_time_constant_s: 0.08 air_accel_std_mps2 { x: 1 y: 2 z: 3 } }"), "a");
  EXPECT_EQ(a.sim.estimator.kind, estimation::EstimatorKind::kAlphaBeta);
  EXPECT_EQ(a.sim.estimator.white_accel_std_mps2, 0.3);  // the α-β tracker's own default
  EXPECT_EQ(a.sim.estimator.attitude_time_constant_s, 0.08);
  EXPECT_EQ(a.sim.estimator.air_accel_std_mps2, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(ParseScenario(With("shield { estimate_error_sigmas: 2.5 }"), "k").shield.estimate_error_sigmas, 2.5);
  ExpectFieldError(With("state_estimator { kind: 9 }"), "state_estimator.kind", "unknown estimator kind 9");
  ExpectFieldError(With("state_estimator { white_accel_std_mps2: 0 }"), "state_estimator.white_accel_std_mps2", "1e-06");
  ExpectFieldError(With("state_estimator { air_correlation_time_s: -1 }"), "state_estimator.air_correlation_time_s", "[");
  ExpectFieldError(With("state_estimator { air_accel_std_mps2 { x: 1 y: 0 z: 1 } }"),
                   "state_estimator.air_accel_std_mps2.y", "> 0");
  ExpectFieldError(With("simulation { attitude_noise_std_rad: -1 }"), "simulation.attitude_noise_std_rad", "[0, 0.1]");
  ExpectFieldError(With("simulation { velocity_filter_accel_std_mps2: 0.3 }"),
                   "simulation.velocity_filter_accel_std_mps2", "state_estimator.white_accel_std_mps2");
  ExpectFieldError(With("shield { estimate_error_sigmas: -1 }"), "shield.estimate_error_sigmas", "[0, 100]");
}

TEST(ScenarioLoaderTest, FileThatCannotBeReadNamesThePath) {
  try {
    LoadScenarioFile(kScenarios + "does_not_exist.textproto");
    ADD_FAILURE();
  } catch (const util::InputError& e) {
    EXPECT_EQ(e.field(), kScenarios + "does_not_exist.textproto");
    EXPECT_STREQ(e.what(), (kScenarios + "does_not_exist.textproto: does not exist").c_str());
  }
}

TEST(ScenarioLoaderTest, AFieldErrorInAFileNamesTheFileAndTheField) {
  const std::string path = ::testing::TempDir() + "/scenario_field_error.textproto";
  std::ofstream(path) << "name: \"x\"\nshield { horizon_steps: 0 }\n";
  try {
    LoadScenarioFile(path);
    ADD_FAILURE();
  } catch (const util::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": field '", 0), 0u) << e.what();
    EXPECT_NE(e.field(), path);  // still the field's path
  }
}

TEST(ScenarioLoaderTest, ADirectoryIsNamedAsOne) {
  try {
    LoadScenarioFile(kScenarios);
    ADD_FAILURE();
  } catch (const util::InputError& e) {
    EXPECT_STREQ(e.what(), (kScenarios + ": is a directory").c_str());
  }
}

TEST(ScenarioLoaderTest, CalibrationMayLoadWithoutAnEnvelope) {
  const std::string text =
      std::string(kMinimal).substr(0, std::string(kMinimal).find("worst_case_envelope"));
  ExpectFieldError(text, "worst_case_envelope", "missing");
  const Scenario s = ParseScenario(text, "t", /*require_envelope=*/false);
  EXPECT_FALSE(s.has_worst_case_envelope);
  EXPECT_FALSE(s.MakeFlightSetup().envelope.has_value());
  // An experiment that lists FIXED_BOX (the shipped four modes) still loads for the envelope's calibration: without
  // an envelope the fixed box is not read, and the experiment is not flown.
  const Scenario listed = ParseScenario(
      text + "experiment { modes: [SHIELD_MODE_RESTRICTIVE, SHIELD_MODE_FIXED_BOX, SHIELD_MODE_LEARNED] }\n", "t",
      /*require_envelope=*/false);
  EXPECT_FALSE(listed.fixed_box.has_value());
  EXPECT_EQ(listed.experiment.modes.size(), 3u);
}

// ---- Each kind of bad input gives its own error.
// -------------------------------------------------

TEST(ScenarioSyntaxTest, UnknownFieldNamesLineColumnAndField) {
  ExpectSyntaxError(Edit("  walls {\n", "  wals {\n"), 5, "no field named \"wals\"");
  ExpectSyntaxError(With("drone { mass: 0.03 }"), 15, "no field named \"mass\"");
}

TEST(ScenarioSyntaxTest, MalformedText) {
  ExpectSyntaxError(Edit("name: \"minimal\"", "name \"minimal\""), 2, "Expected \":\"");
  ExpectSyntaxError(Edit("    z_max_m: 1\n  }\n", "    z_max_m: 1\n"), 10,
                    "worst_case_envelope");  // unbalanced
  ExpectSyntaxError(With("world { }"), 15, "specified multiple times");
  ExpectSyntaxError(With("drone { mass_kg: \"heavy\" }"), 15, "double");  // wrong type
  // protobuf's parser reports an unknown enum value at the token after it (here line 4, column 1).
  ExpectSyntaxError(Edit("SHIELD_MODE_LEARNED", "SHIELD_MODE_CAUTIOUS"), 4,
                    "Unknown enumeration value of \"SHIELD_MODE_CAUTIOUS\" for field \"mode\"");
  ExpectSyntaxError(With("shield { horizon_steps: 1.5 }"), 15, "integer");
}

TEST(ScenarioValidationTest, MissingRequiredFields) {
  ExpectFieldError(Edit("name: \"minimal\"", ""), "name", "missing");
  ExpectFieldError(Edit("mode: SHIELD_MODE_LEARNED", ""), "mode", "missing");
  ExpectFieldError(Edit("mode: SHIELD_MODE_LEARNED", "mode: SHIELD_MODE_UNSPECIFIED"), "mode",
                   "missing");
  ExpectFieldError(Edit("    z_max_m: 1\n", ""), "world.walls[0].z_max_m", "missing");
  ExpectFieldError(Edit("    name: \"block\"\n", ""), "world.walls[0].name", "missing");
  std::string no_world = kMinimal;
  no_world.erase(no_world.find("world {"),
                 no_world.find("worst_case_envelope") - no_world.find("world {"));
  ExpectFieldError(no_world, "world", "missing");
}

TEST(ScenarioValidationTest, NonFiniteNumbers) {
  ExpectFieldError(With("drone { mass_kg: nan }"), "drone.mass_kg", "finite");
  ExpectFieldError(Edit("polygon_xy { x: 2 y: 1 }", "polygon_xy { x: inf y: 1 }"),
                   "world.walls[0].polygon_xy[1].x", "finite");
  ExpectFieldError(Edit("upper: [0.003, 0.003, 0.003, 0.05", "upper: [0.003, 0.003, 0.003, -inf"),
                   "worst_case_envelope.upper[3]", "finite");
}

TEST(ScenarioValidationTest, OutOfRangeValues) {
  ExpectFieldError(With("shield { horizon_steps: 0 }"), "shield.horizon_steps", "[1, 200]");
  ExpectFieldError(With("drone { max_tilt_rad: 2 }"), "drone.max_tilt_rad", "(0, pi/2)");
  ExpectFieldError(With("drone { thrust_max_n: 0.3 }"), "drone.thrust_max_n", "hover thrust");
  ExpectFieldError(With("drone { footprint_half_extents_m { x: 0.05 y: 0 z: 0.03 } }"),
                   "drone.footprint_half_extents_m.y", "> 0");
  ExpectFieldError(With("field { wall_decay_length_m: 0 }"), "field.wall_decay_length_m", "> 0");
  ExpectFieldError(With("field { calm_turbulence_std_mps2 { x: 0.1 y: -0.1 z: 0 } }"),
                   "field.calm_turbulence_std_mps2.y", ">= 0");
  ExpectFieldError(With("control { period_s: 0 }"), "control.period_s", "[0.0001, 1]");
  ExpectFieldError(With("dlu { k_sigma: -3 }"), "dlu.k_sigma", "> 0");
  ExpectFieldError(With("dlu { learned_dimensions: [3, 6] }"), "dlu.learned_dimensions[1]",
                   "[0, 5]");
  ExpectFieldError(With("dlu { calibration { target_coverage: 1.0 } }"),
                   "dlu.calibration.target_coverage", "(0, 1)");
  ExpectFieldError(With("policy { adam { beta1: 1.0 } }"), "policy.adam.beta1", "[0, 1)");
  ExpectFieldError(With("experiment { flights_per_mode: 0 }"), "experiment.flights_per_mode",
                   "[1, 1000]");
  ExpectFieldError(With("simulation { mocap_noise_std_m: -0.001 }"), "simulation.mocap_noise_std_m",
                   "[0, 0.1]");
  ExpectFieldError(With("flight_plan { stable_steps: 0 }"), "flight_plan.stable_steps",
                   "[1, 1000000]");
  ExpectFieldError(Edit("worst_case_envelope {", "worst_case_envelope {\n  margin: 0.5"),
                   "worst_case_envelope.margin", "[1, 100]");
}

TEST(ScenarioValidationTest, BoundRuleAndItsValidityCalibration) {
  EXPECT_EQ(ParseScenario(kMinimal, "t").dlu.bound_rule, learning::BoundRule::kPaperK3);
  const Scenario calibrated = ParseScenario(
      With("dlu { bound_rule: CALIBRATED validity_calibration { target_validity: 0.95 gamma: 0.1 k_min: 1 k_max: 8 } }"), "t");
  EXPECT_EQ(calibrated.dlu.bound_rule, learning::BoundRule::kCalibrated);
  EXPECT_EQ(calibrated.dlu.validity_calibration.target_validity, 0.95);
  EXPECT_EQ(calibrated.dlu.validity_calibration.gamma, 0.1);
  EXPECT_EQ(calibrated.dlu.validity_calibration.k_min, 1.0);
  EXPECT_EQ(calibrated.dlu.validity_calibration.k_max, 8.0);
  EXPECT_EQ(calibrated.DluConfigFor(ShieldMode::kLearned).bound_rule, learning::BoundRule::kCalibrated);
  // SHIELD_MODE_LEARNED_CALIBRATED: CALIBRATED whatever dlu.bound_rule says, with the scenario's calibration settings.
  const Scenario windowed = ParseScenario(With("dlu { bound_rule: WINDOWED_COVERAGE }"), "t");
  EXPECT_EQ(windowed.DluConfigFor(ShieldMode::kLearned).bound_rule, learning::BoundRule::kWindowedCoverage);
  EXPECT_EQ(windowed.DluConfigFor(ShieldMode::kLearnedCalibrated).bound_rule, learning::BoundRule::kCalibrated);
  EXPECT_EQ(calibrated.DluConfigFor(ShieldMode::kLearnedCalibrated).validity_calibration.target_validity, 0.95);
  const Scenario single = ParseScenario(Edit("mode: SHIELD_MODE_LEARNED", "mode: SHIELD_MODE_LEARNED_CALIBRATED"), "t");
  EXPECT_EQ(single.mode, ShieldMode::kLearnedCalibrated);
  EXPECT_EQ(single.DluConfigFor(single.mode).bound_rule, learning::BoundRule::kCalibrated);
  EXPECT_EQ(ParseScenario(With("dlu { calibration { enabled: true } }"), "t").dlu.bound_rule,
            learning::BoundRule::kWindowedCoverage);
  EXPECT_EQ(ParseScenario(With("dlu { bound_rule: PAPER_K3 }"), "t").dlu.bound_rule, learning::BoundRule::kPaperK3);
  ExpectFieldError(With("dlu { bound_rule: CALIBRATED calibration { enabled: true } }"), "dlu.calibration.enabled",
                   "WINDOWED_COVERAGE");
  ExpectFieldError(With("dlu { validity_calibration { target_validity: 1.0 } }"),
                   "dlu.validity_calibration.target_validity", "(0, 1)");
  ExpectFieldError(With("dlu { validity_calibration { target_validity: 0 } }"),
                   "dlu.validity_calibration.target_validity", "(0, 1)");
  ExpectFieldError(With("dlu { validity_calibration { gamma: 0 } }"), "dlu.validity_calibration.gamma", "> 0");
  ExpectFieldError(With("dlu { validity_calibration { k_min: -1 } }"), "dlu.validity_calibration.k_min", "> 0");
  ExpectFieldError(With("dlu { validity_calibration { k_min: 5 k_max: 4 } }"), "dlu.validity_calibration.k_max",
                   ">= k_min");
  ExpectSyntaxError(With("dlu { bound_rule: K3 }"), 15, "K3");
}

const char* const kFixedBox = R"text(
fixed_box {
  lower: [-0.001, -0.001, -0.001, -0.02, -0.02, -0.02]
  upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02]
  target_validity: 0.99
  horizon_steps: 10
  calibration_seeds: [2000, 2001]
  provenance: "test"
}
)text";

TEST(ScenarioValidationTest, FixedBoxIsReadAndValidated) {
  const Scenario s = ParseScenario(With(kFixedBox), "t");
  ASSERT_TRUE(s.fixed_box.has_value());
  EXPECT_DOUBLE_EQ(s.fixed_box->box.upper(3), 0.02);
  EXPECT_DOUBLE_EQ(s.fixed_box->box.lower(0), -0.001);
  EXPECT_DOUBLE_EQ(s.fixed_box->target_validity, 0.99);
  EXPECT_EQ(s.fixed_box->calibration_seeds, (std::vector<std::uint64_t>{2000, 2001}));
  EXPECT_FALSE(ParseScenario(kMinimal, "t").fixed_box.has_value());
  EXPECT_NO_THROW(s.RequireFixedBoxFor(ShieldMode::kFixedBox));
  // The fixed-box mode flies with the learned mode's DLU (the policy trains as there), not the restrictive one.
  EXPECT_FALSE(s.DluConfigFor(ShieldMode::kFixedBox).restrictive);

  const std::string fixed = With(kFixedBox);
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string text = fixed;
    text.replace(text.rfind(from), from.size(), to);
    return text;
  };
  ExpectFieldError(edit("upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02]", "upper: [0.001, 0.001, -0.002, 0.02, 0.02, 0.02]"),
                   "fixed_box.upper[2]", "must be >= lower[2]");
  ExpectFieldError(edit("upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02]", "upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.06]"),
                   "fixed_box.upper[5]", "worst_case_envelope.upper[5]");
  ExpectFieldError(edit("lower: [-0.001, -0.001, -0.001, -0.02, -0.02, -0.02]", "lower: [-0.004, -0.001, -0.001, -0.02, -0.02, -0.02]"),
                   "fixed_box.lower[0]", "worst_case_envelope.lower[0]");
  ExpectFieldError(edit("upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02]", "upper: [0.001, nan, 0.001, 0.02, 0.02, 0.02]"),
                   "fixed_box.upper[1]", "finite");
  ExpectFieldError(edit("upper: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02]", "upper: [0.001, 0.001]"), "fixed_box.upper", "6");
  ExpectFieldError(edit("target_validity: 0.99", "target_validity: 0"), "fixed_box.target_validity", "(0, 1]");
  ExpectFieldError(edit("horizon_steps: 10", "horizon_steps: 7"), "fixed_box.horizon_steps", "recalibrate");
}

TEST(ScenarioValidationTest, TheFixedBoxModeNeedsAFixedBox) {
  ExpectFieldError(Edit("mode: SHIELD_MODE_LEARNED", "mode: SHIELD_MODE_FIXED_BOX"), "fixed_box", "missing");
  ExpectFieldError(With("experiment { modes: [SHIELD_MODE_RESTRICTIVE, SHIELD_MODE_FIXED_BOX] }"), "experiment.modes[1]",
                   "fixed_box");
  const Scenario s = ParseScenario(kMinimal, "t");
  try {
    s.RequireFixedBoxFor(ShieldMode::kFixedBox);
    ADD_FAILURE() << "no error";
  } catch (const util::InputError& e) {
    EXPECT_EQ(e.field(), "fixed_box");
  }
  EXPECT_NO_THROW(s.RequireFixedBoxFor(ShieldMode::kLearned));
  const Scenario fixed = ParseScenario(Edit("mode: SHIELD_MODE_LEARNED", "mode: SHIELD_MODE_FIXED_BOX") + kFixedBox, "t");
  EXPECT_EQ(fixed.mode, ShieldMode::kFixedBox);
  // Without experiment.modes, every mode the scenario can fly: fixed_box only with a fixed box.
  EXPECT_EQ(s.experiment.modes, (std::vector<ShieldMode>{ShieldMode::kRestrictive, ShieldMode::kLearned, ShieldMode::kLearnedCalibrated}));
  EXPECT_EQ(fixed.experiment.modes, (std::vector<ShieldMode>{ShieldMode::kRestrictive, ShieldMode::kFixedBox, ShieldMode::kLearned,
                                                            ShieldMode::kLearnedCalibrated}));
}

TEST(ScenarioValidationTest, WrongSizes) {
  ExpectFieldError(With("shield { target_half_widths: [0.1, 0.1] }"), "shield.target_half_widths",
                   "expected 6 values, got 2");
  ExpectFieldError(
      Edit("lower: [-0.003, -0.003, -0.003, -0.05, -0.05, -0.05]", "lower: [-0.003, -0.05]"),
      "worst_case_envelope.lower", "expected 6 values, got 2");
  ExpectFieldError(With("control { lqr { q_diag: [1, 2, 3] } }"), "control.lqr.q_diag",
                   "expected 6 values");
  ExpectFieldError(With("policy { initial_log_std: [-3] }"), "policy.initial_log_std",
                   "expected 3 values");
}

TEST(ScenarioValidationTest, GeometryThatIsNotConvexOrDegenerate) {
  // A dent: (1.5, 1.5) pushed inwards between (2, 2) and (1, 2).
  ExpectFieldError(
      Edit("polygon_xy { x: 1 y: 2 }", "polygon_xy { x: 1.5 y: 1.5 } polygon_xy { x: 1 y: 2 }"),
      "world.walls[0].polygon_xy", "not convex (turns both ways");
  ExpectFieldError(
      Edit("polygon_xy { x: 2 y: 1 }", "polygon_xy { x: 1.5 y: 1 } polygon_xy { x: 2 y: 1 }"),
      "world.walls[0].polygon_xy", "collinear");
  ExpectFieldError(
      Edit("polygon_xy { x: 2 y: 1 }", "polygon_xy { x: 1 y: 1 } polygon_xy { x: 2 y: 1 }"),
      "world.walls[0].polygon_xy", "coincide");
  EXPECT_NO_THROW(
      ParseScenario(Edit(" polygon_xy { x: 1 y: 2 }", ""), "triangle"));  // a triangle is fine
  ExpectFieldError(Edit("polygon_xy { x: 1 y: 1 } polygon_xy { x: 2 y: 1 } polygon_xy { x: 2 y: 2 "
                        "} polygon_xy { x: 1 y: 2 }",
                        "polygon_xy { x: 1 y: 1 } polygon_xy { x: 2 y: 1 }"),
                   "world.walls[0].polygon_xy", "at least 3 vertices");
  // A pentagram: every turn the same way, but it winds twice.
  std::string star;
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * M_PI * (2 * k) / 5.0;
    star += "polygon_xy { x: " + std::to_string(5 + std::cos(a)) +
            " y: " + std::to_string(5 + std::sin(a)) + " } ";
  }
  ExpectFieldError(Edit("polygon_xy { x: 1 y: 1 } polygon_xy { x: 2 y: 1 } polygon_xy { x: 2 y: 2 "
                        "} polygon_xy { x: 1 y: 2 }",
                        star),
                   "world.walls[0].polygon_xy", "self-intersecting");
  ExpectFieldError(Edit("z_max_m: 1", "z_min_m: 1 z_max_m: 1"), "world.walls[0].z_max_m",
                   "> z_min_m");
}

TEST(ScenarioValidationTest, DuplicatesAndInconsistentValues) {
  ExpectFieldError(
      Edit("world {",
           "world {\n  walls { name: \"block\" polygon_xy { x: 5 y: 5 } polygon_xy { x: 6 y: 5 } "
           "polygon_xy { x: 6 y: 6 } z_max_m: 1 }"),
      "world.walls[1].name", "duplicate");
  ExpectFieldError(Edit("upper: [0.003, 0.003, 0.003, 0.05", "upper: [0.003, 0.003, 0.003, -0.06"),
                   "worst_case_envelope.upper[3]", ">= lower[3]");
  ExpectFieldError(With("simulation { substeps_per_period: 5 }"), "simulation.substeps_per_period",
                   "below 500 Hz");
  ExpectFieldError(With("simulation { mocap_period_substeps: 3 }"),
                   "simulation.mocap_period_substeps", "divide");
  ExpectFieldError(With("dlu { log_capacity: 15 }"), "dlu.log_capacity",
                   ">= 2 * shield.horizon_steps + 1 = 21");
  ExpectFieldError(With("dlu { learned_dimensions: [3, 3] }"), "dlu.learned_dimensions[1]",
                   "duplicate");
  ExpectFieldError(With("dlu { calibration { window: 10 min_samples: 20 } }"),
                   "dlu.calibration.min_samples", "<= window");
  ExpectFieldError(With("policy { initial_log_std: [-3, -3, 5] }"), "policy.initial_log_std[2]",
                   "[-7, 1]");
  ExpectFieldError(With("policy { log_std_min: 0 log_std_max: -1 }"), "policy.log_std_max",
                   ">= log_std_min");
  ExpectFieldError(With("flight_plan { landing_altitude_m: 0.01 }"),
                   "flight_plan.landing_altitude_m", "rest height");
  ExpectFieldError(With("flight_plan { end_y_m: 0.5 }"), "flight_plan.end_y_m",
                   "> coarse_until_y_m");
  ExpectFieldError(With("flight_plan { min_goal_dwell_s: 30 goal_timeout_s: 20 }"),
                   "flight_plan.goal_timeout_s", "> min_goal_dwell_s");
  ExpectFieldError(With("flight_plan { start_xy_m { x: 1.5 y: 1.5 } coarse_until_y_m: 1.5 }"),
                   "flight_plan.start_xy_m", "touches wall 'block'");
  ExpectFieldError(With("experiment { modes: [SHIELD_MODE_LEARNED, SHIELD_MODE_LEARNED] }"),
                   "experiment.modes[1]", "duplicate");
  ExpectFieldError(
      Edit("world {", "world {\n  canyon { narrow_y_min_m: 1.65 narrow_y_max_m: 1.6 }"),
      "world.canyon", "narrow_y_min_m");
  ExpectFieldError(Edit("world {", "world {\n  evaluation_region { y_min_m: 1.7 y_max_m: 1.2 }"),
                   "world.evaluation_region.y_max_m", "> y_min_m");
}

}  // namespace
}  // namespace skyshield::config

namespace skyshield::config {
namespace {

TEST(ScenarioLoaderTest, TheCrazyflieBlockIsReadWithItsDefaults) {
  EXPECT_FALSE(ParseScenario(kMinimal, "m").crazyflie.has_value());
  const Scenario s = ParseScenario(With("crazyflie { uri: \"radio://0/80/2M/E7E7E7E7E7\" low_battery_v: 3.2 }"), "c");
  ASSERT_TRUE(s.crazyflie.has_value());
  EXPECT_EQ(s.crazyflie->uri, "radio://0/80/2M/E7E7E7E7E7");
  EXPECT_DOUBLE_EQ(s.crazyflie->low_battery_v, 3.2);
  EXPECT_DOUBLE_EQ(s.crazyflie->position_std_m, 0.002);
  EXPECT_DOUBLE_EQ(s.crazyflie->link_lost_after_s, 0.3);
  EXPECT_DOUBLE_EQ(s.crazyflie->thrust_a, 2.130295e-11);
  EXPECT_DOUBLE_EQ(s.crazyflie->request_timeout_s, 0.1);
  EXPECT_EQ(s.crazyflie->state_source, CrazyflieStateSource::kOnboard);
  const Scenario mocap = ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" state_source: \"mocap\" }"), "c");
  EXPECT_EQ(mocap.crazyflie->state_source, CrazyflieStateSource::kMocap);
  const Scenario onboard = ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" state_source: \"onboard\" }"), "c");
  EXPECT_EQ(onboard.crazyflie->state_source, CrazyflieStateSource::kOnboard);
  EXPECT_TRUE(s.crazyflie->setpoints_on_arrival);
  EXPECT_FALSE(ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" setpoint_timing: \"at_tick\" }"), "c")
                   .crazyflie->setpoints_on_arrival);
  EXPECT_TRUE(ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" setpoint_timing: \"on_arrival\" }"), "c")
                  .crazyflie->setpoints_on_arrival);
  EXPECT_TRUE(s.crazyflie->tick_after_state);
  EXPECT_TRUE(ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" tick_phase: \"after_state\" }"), "c")
                  .crazyflie->tick_after_state);
  EXPECT_FALSE(ParseScenario(With("crazyflie { uri: \"udp://127.0.0.1:19850\" tick_phase: \"free\" }"), "c")
                   .crazyflie->tick_after_state);
}

TEST(ScenarioLoaderTest, BadCrazyflieFieldsAreNamed) {
  ExpectFieldError(With("crazyflie { }"), "crazyflie.uri", "required");
  ExpectFieldError(With("crazyflie { uri: \"usb://0\" }"), "crazyflie.uri", "radio:// or udp://");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" low_battery_v: 5 }"), "crazyflie.low_battery_v", "[0, 4.2]");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" position_std_m: -1 }"), "crazyflie.position_std_m", "");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" link_lost_after_s: 0 }"), "crazyflie.link_lost_after_s", "");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" thrust_a: nan }"), "crazyflie.thrust_a", "");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" request_timeout_s: 60 }"), "crazyflie.request_timeout_s", "<= 10");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" state_source: \"vicon\" }"), "crazyflie.state_source",
                   "\"onboard\" or \"mocap\", got \"vicon\"");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" state_source: \"\" }"), "crazyflie.state_source", "");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" setpoint_timing: \"later\" }"), "crazyflie.setpoint_timing",
                   "\"on_arrival\" or \"at_tick\", got \"later\"");
  ExpectFieldError(With("crazyflie { uri: \"udp://127.0.0.1:19850\" tick_phase: \"locked\" }"), "crazyflie.tick_phase",
                   "\"free\" or \"after_state\", got \"locked\"");
}

}  // namespace
}  // namespace skyshield::config
