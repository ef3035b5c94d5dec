// `--mode` (services/skyshield/mode_option.h) knows every shield mode, and the local stack hands each mode to the
// disturbance predictor (the one service whose behaviour depends on it).
#include "skyshield/mode_option.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "skyshield/local_stack.h"

namespace skyshield::cli {
namespace {

std::optional<config::ShieldMode> Parse(const std::vector<std::string>& args) {
  CLI::App app;
  std::optional<config::ShieldMode> mode;
  AddShieldModeOption(app, mode, "test");
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
  return mode;
}

TEST(ShieldModeOption, ParsesEveryModeName) {
  EXPECT_EQ(Parse({"--mode", "restrictive"}), config::ShieldMode::kRestrictive);
  EXPECT_EQ(Parse({"--mode", "learned"}), config::ShieldMode::kLearned);
  EXPECT_EQ(Parse({"--mode", "fixed_box"}), config::ShieldMode::kFixedBox);
  EXPECT_EQ(Parse({"--mode", "learned_calibrated"}), config::ShieldMode::kLearnedCalibrated);
  EXPECT_FALSE(Parse({}).has_value());
}

TEST(ShieldModeOption, RefusesOtherNames) {
  EXPECT_THROW(Parse({"--mode", "calibrated"}), CLI::ValidationError);
  EXPECT_THROW(Parse({"--mode", "learned-calibrated"}), CLI::ValidationError);
  EXPECT_THROW(Parse({"--mode", "LEARNED"}), CLI::ValidationError);
}

TEST(LocalStackServiceArgs, ThePredictorGetsTheModeFlown) {
  const std::pair<config::ShieldMode, const char*> cases[] = {{config::ShieldMode::kRestrictive, "--restrictive"},
                                                              {config::ShieldMode::kLearned, "--learned"},
                                                              {config::ShieldMode::kFixedBox, "--fixed-box"},
                                                              {config::ShieldMode::kLearnedCalibrated, "--learned-calibrated"}};
  for (const auto& [mode, flag] : cases) {
    LocalStackOptions options;
    options.scenario_path = "scenario.textproto";
    options.mode = mode;
    options.log_dir = ::testing::TempDir() + "/mode_option_test_logs";
    const LocalStack stack(options);
    const std::vector<std::string> args = stack.ServiceArgs("disturbance_predictor");
    EXPECT_NE(std::find(args.begin(), args.end(), flag), args.end()) << flag;
    int mode_flags = 0;
    for (const char* other : {"--restrictive", "--learned", "--fixed-box", "--learned-calibrated"}) {
      mode_flags += static_cast<int>(std::count(args.begin(), args.end(), other));
    }
    EXPECT_EQ(mode_flags, 1) << flag;
  }
}


// `--services`: names of the stack, comma-separated, no repeats; a gateway started on one host waits for every
// service of the stack, wherever the others run.
TEST(LocalStackServices, ParsesTheListAndRefusesUnknownOrRepeatedNames) {
  const LocalStackOptions defaults;
  EXPECT_EQ(ParseServiceList("safety_verifier", defaults.services), std::vector<std::string>{"safety_verifier"});
  EXPECT_EQ(ParseServiceList("mission,disturbance_predictor,policy", defaults.services),
            (std::vector<std::string>{"mission", "disturbance_predictor", "policy"}));
  EXPECT_THROW(ParseServiceList("verifier", defaults.services), std::invalid_argument);
  EXPECT_THROW(ParseServiceList("policy,policy", defaults.services), std::invalid_argument);
  EXPECT_THROW(ParseServiceList("policy,", defaults.services), std::invalid_argument);
  EXPECT_THROW(ParseServiceList("", defaults.services), std::invalid_argument);
  try {
    ParseServiceList("mission,verifier", defaults.services);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'verifier'"), std::string::npos) << e.what();
  }
}

TEST(LocalStackServices, TheGatewayWaitsForTheWholeStackWhenOnlyItRunsHere) {
  LocalStackOptions options;
  options.scenario_path = "scenario.textproto";
  options.log_dir = ::testing::TempDir() + "/mode_option_test_logs";
  options.run_here = {"drone_gateway"};
  options.record_path = options.log_dir + "/flight.skyrec";
  const LocalStack stack(options);
  const std::vector<std::string> args = stack.ServiceArgs("drone_gateway");
  const auto readers = std::find(args.begin(), args.end(), "--wait-readers");
  ASSERT_NE(readers, args.end());
  EXPECT_EQ(*(readers + 1), "5");  // four services and the recorder, none of them on this host
  const auto wait_for = std::find(args.begin(), args.end(), "--wait-for");
  ASSERT_NE(wait_for, args.end());
  EXPECT_EQ(*(wait_for + 1), "record,mission,disturbance_predictor,policy,safety_verifier");
}

}  // namespace
}  // namespace skyshield::cli
