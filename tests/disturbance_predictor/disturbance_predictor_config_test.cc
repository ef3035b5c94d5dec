// The scenario → DisturbancePredictorConfig mapping, on the shipped canyon scenario in both modes.
#include "disturbance_predictor/disturbance_predictor_config.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "util/input_error.h"

#include "config/scenario_loader.h"

namespace skyshield::disturbance_predictor {
namespace {

constexpr const char* kCanyon = "deploy/scenarios/canyon.textproto";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(BuildDisturbancePredictorConfig, MapsTheScenarioInLearnedMode) {
  const config::Scenario scenario = config::LoadScenarioFile(kCanyon);
  ASSERT_EQ(scenario.mode, config::ShieldMode::kLearned);
  const DisturbancePredictorConfig c = BuildDisturbancePredictorConfig(scenario);
  EXPECT_EQ(c.quadrotor.mass_kg, scenario.quadrotor.mass_kg);
  EXPECT_EQ(c.dt_s, scenario.control_period_s);
  EXPECT_EQ(c.dlu.horizon, scenario.shield.horizon_steps);
  EXPECT_EQ(c.dlu.learned_dimensions, scenario.dlu.learned_dimensions);
  EXPECT_EQ(c.dlu.k_sigma, scenario.dlu.k_sigma);
  EXPECT_EQ(c.dlu.min_training_samples, scenario.dlu.min_training_samples);
  EXPECT_EQ(c.dlu.worst_case_lower, scenario.dlu.worst_case_lower);
  EXPECT_EQ(c.dlu.worst_case_upper, scenario.dlu.worst_case_upper);
  EXPECT_FALSE(c.dlu.restrictive);
  EXPECT_EQ(c.drone_id, DisturbancePredictorConfig{}.drone_id);
  EXPECT_NO_THROW(DisturbancePredictorCore core(c));
}

TEST(BuildDisturbancePredictorConfig, ARestrictiveScenarioGivesARestrictiveDlu) {
  std::string text = ReadFile(kCanyon);
  const std::string learned = "\nmode: SHIELD_MODE_LEARNED";
  const size_t at = text.find(learned);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, learned.size(), "\nmode: SHIELD_MODE_RESTRICTIVE");
  const config::Scenario scenario = config::ParseScenario(text, kCanyon);
  ASSERT_EQ(scenario.mode, config::ShieldMode::kRestrictive);
  EXPECT_TRUE(BuildDisturbancePredictorConfig(scenario).dlu.restrictive);
}

TEST(BuildDisturbancePredictorConfig, TheFixedBoxModePublishesTheScenariosBoxWithTheLearnedDlu) {
  const config::Scenario scenario = config::LoadScenarioFile(kCanyon);
  ASSERT_TRUE(scenario.fixed_box.has_value());
  const DisturbancePredictorConfig c = BuildDisturbancePredictorConfig(scenario, config::ShieldMode::kFixedBox);
  ASSERT_TRUE(c.fixed_box.has_value());
  EXPECT_EQ(c.fixed_box->upper, scenario.fixed_box->box.upper);
  EXPECT_FALSE(c.dlu.restrictive);
  EXPECT_NO_THROW(DisturbancePredictorCore core(c));
  EXPECT_FALSE(BuildDisturbancePredictorConfig(scenario, config::ShieldMode::kLearned).fixed_box.has_value());

  config::Scenario without = scenario;
  without.fixed_box.reset();
  EXPECT_THROW(BuildDisturbancePredictorConfig(without, config::ShieldMode::kFixedBox), util::InputError);
}

TEST(BuildDisturbancePredictorConfig, TheCalibratedModeLearnsWithTheCalibratedRuleWhateverTheScenarioSays) {
  const config::Scenario scenario = config::LoadScenarioFile(kCanyon);
  ASSERT_EQ(scenario.dlu.bound_rule, learning::BoundRule::kPaperK3);
  // The learned mode keeps dlu.bound_rule (the paper's μ̂ ± 3σ̂ in the shipped scenarios).
  EXPECT_EQ(BuildDisturbancePredictorConfig(scenario, config::ShieldMode::kLearned).dlu.bound_rule, learning::BoundRule::kPaperK3);
  const DisturbancePredictorConfig c = BuildDisturbancePredictorConfig(scenario, config::ShieldMode::kLearnedCalibrated);
  EXPECT_EQ(c.dlu.bound_rule, learning::BoundRule::kCalibrated);
  EXPECT_FALSE(c.dlu.restrictive);
  EXPECT_FALSE(c.fixed_box.has_value());
  EXPECT_EQ(c.dlu.validity_calibration.target_validity, scenario.dlu.validity_calibration.target_validity);
  EXPECT_NO_THROW(DisturbancePredictorCore core(c));
}

}  // namespace
}  // namespace skyshield::disturbance_predictor
