// `--mode` (services/skyshield/mode_option.h) knows every shield mode, and the local stack hands each mode to the
// disturbance predictor (the one service whose behaviour depends on it).
#include "skyshield/mode_option.h"

#include <algorithm>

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

}  // namespace
}  // namespace skyshield::cli
