// `skyshield verify`: parsing and validation of JSON cases, the verdicts of the documented example cases,
// and the executable's exit codes and one-line errors.
#include "skyshield/verify_case.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "util/input_error.h"

namespace skyshield::cli {
namespace {

using nlohmann::json;

json LoadCase(const std::string& name) {
  std::ifstream in(std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/cases/" + name);
  return json::parse(in);
}

json MinimalCase() {
  return json::parse(R"({
    "state": [0, 0, 1, 0, 0, 0], "goal": [0, 0, 1, 0, 0, 0],
    "action": {"thrust_n": 0.31392, "roll_rad": 0, "pitch_rad": 0},
    "disturbance": {"lower": [0, 0, 0, -0.005, -0.005, -0.005], "upper": [0, 0, 0, 0.005, 0.005, 0.005]}})");
}

std::string ErrorFor(const json& document) {
  try {
    ParseVerifyCase(document);
  } catch (const util::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VerifyCase, DocumentedCasesGiveTheirDocumentedVerdicts) {
  const json hover = EvaluateVerifyCase(ParseVerifyCase(LoadCase("hover_at_goal.json")));
  EXPECT_EQ(hover["safe"], true);
  EXPECT_EQ(hover["source"], "policy");
  EXPECT_DOUBLE_EQ(hover["command"]["thrust_n"].get<double>(), 0.31392);

  const json wall = EvaluateVerifyCase(ParseVerifyCase(LoadCase("toward_wall.json")));
  EXPECT_EQ(wall["safe"], false);
  EXPECT_EQ(wall["reason"], "obstacle");
  EXPECT_EQ(wall["step"], 5);
  EXPECT_EQ(wall["obstacle_index"], 0);
  EXPECT_EQ(wall["source"], "backup");

  const json tilt = EvaluateVerifyCase(ParseVerifyCase(LoadCase("full_tilt.json")));
  EXPECT_EQ(tilt["safe"], false);
  EXPECT_EQ(tilt["reason"], "not_recoverable");
  EXPECT_EQ(tilt["source"], "backup");

  json learned = LoadCase("worst_case_bounds.json");
  EXPECT_EQ(EvaluateVerifyCase(ParseVerifyCase(learned))["safe"], false);
  learned["disturbance"] = MinimalCase()["disturbance"];
  EXPECT_EQ(EvaluateVerifyCase(ParseVerifyCase(learned))["safe"], true);
}

TEST(VerifyCase, EachMalformedFieldIsNamed) {
  json c = MinimalCase();
  c.erase("state");
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'state': missing"));
  c = MinimalCase();
  c["state"][3] = "fast";
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'state[3]': expected a number"));
  c = MinimalCase();
  c["goal"] = json::array({0, 0, 1});
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'goal': expected 6 numbers, got 3"));
  c = MinimalCase();
  c["action"].erase("pitch_rad");
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'action.pitch_rad': missing"));
  c = MinimalCase();
  c["action"]["yaw_rad"] = 0.0;
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'action.yaw_rad': unknown field"));
  c = MinimalCase();
  c["disturbance"]["lower"][4] = 1.0;
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'disturbance.lower[4]': lower bound exceeds upper bound"));
  c = MinimalCase();
  c["params"] = json{{"horizon_steps", 0}};
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'params.horizon_steps': must be in [1, 200]"));
  c["params"] = json{{"horizon_steps", 2.5}};
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'params.horizon_steps': expected an integer"));
  c["params"] = json{{"dt_s", -0.02}};
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'params.dt_s': must be in"));
  c["params"] = json{{"thrust_max_n", 0.1}};  // cannot hover
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'params'"));
  c["params"] = json{{"lqr_r_diag", json::array({1, 0, 1})}};
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'params.lqr_r_diag[1]': must be > 0"));
  c = MinimalCase();
  c["obstacles"] = json::array({json{{"polygon_xy", json::array({json::array({0, 0}), json::array({1, 0})})}, {"z_min_m", 0}, {"z_max_m", 1}}});
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'obstacles[0].polygon_xy'"));
  c["obstacles"] = json::array({json{{"polygon_xy", json::array({json::array({0, 0}), json::array({1, 0}), json::array({2, 0})})},
                                     {"z_min_m", 0}, {"z_max_m", 1}}});
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'obstacles[0]'"));  // collinear: not a convex polygon
  EXPECT_THAT(ErrorFor(json::array({1, 2})), ::testing::HasSubstr("field '<root>': expected an object"));
  c = MinimalCase();
  c["state"][0] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ErrorFor(c), ::testing::HasSubstr("field 'state[0]': expected a finite number"));
}

struct CommandResult {
  int exit_code;
  std::string out;
};

CommandResult RunCli(const std::string& arguments, const std::string& input) {
  // One file per test and call: ctest runs the tests of this binary in parallel processes.
  static int call = 0;
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string input_path = ::testing::TempDir() + "/verify_input_" + test->name() + "_" + std::to_string(call++) + ".txt";
  std::ofstream(input_path) << input;
  const std::string command = std::string(SKYSHIELD_CLI_PATH) + " " + arguments + " < " + input_path + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) out += buffer.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

TEST(VerifyCommand, PrintsOneVerdictAndExitsZero) {
  const CommandResult result = RunCli("verify -", MinimalCase().dump());
  EXPECT_EQ(result.exit_code, 0);
  const json verdict = json::parse(result.out);
  EXPECT_EQ(verdict["safe"], true);
  EXPECT_EQ(verdict["reason"], "safe");
  EXPECT_EQ(verdict["source"], "policy");
}

TEST(VerifyCommand, MalformedInputIsAOneLineErrorWithExitCodeTwo) {
  const CommandResult not_json = RunCli("verify -", "{\"state\": [1, 2,");
  EXPECT_EQ(not_json.exit_code, 2);
  EXPECT_THAT(not_json.out, ::testing::HasSubstr("<stdin>: not valid JSON at line 1, column 17"));
  EXPECT_THAT(not_json.out, ::testing::Not(::testing::HasSubstr("json.exception")));  // no library text
  EXPECT_EQ(std::count(not_json.out.begin(), not_json.out.end(), '\n'), 1);
  json c = MinimalCase();
  c["disturbance"]["upper"] = "wide";
  const CommandResult bad_field = RunCli("verify", c.dump());
  EXPECT_EQ(bad_field.exit_code, 2);
  EXPECT_THAT(bad_field.out, ::testing::HasSubstr("field 'disturbance.upper'"));
  const CommandResult missing = RunCli("verify /nonexistent/case.json", "");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.out, "skyshield verify: /nonexistent/case.json: does not exist\n");
  const CommandResult directory = RunCli("verify " + ::testing::TempDir(), "");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_EQ(directory.out, "skyshield verify: " + ::testing::TempDir() + ": is a directory\n");
  EXPECT_EQ(RunCli("verify", R"({"state": [1e999, 0, 1, 0, 0, 0]})").exit_code, 2);  // overflows to infinity
  EXPECT_EQ(RunCli("verify --no-such-flag", "").exit_code, 2);
}

TEST(VerifyCommand, BatchModeAnswersEveryLineInOrder) {
  json unsafe = MinimalCase();
  unsafe["action"]["pitch_rad"] = 0.35;
  const std::string input = MinimalCase().dump() + "\n" + "{broken\n" + unsafe.dump() + "\n";
  const CommandResult result = RunCli("verify --batch", input);
  EXPECT_EQ(result.exit_code, 2);  // one malformed line
  std::istringstream lines(result.out);
  std::vector<json> verdicts;
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.front() == '{') verdicts.push_back(json::parse(line));
  }
  ASSERT_EQ(verdicts.size(), 3u);
  EXPECT_EQ(verdicts[0]["safe"], true);
  EXPECT_TRUE(verdicts[1].contains("error"));
  EXPECT_THAT(verdicts[1]["error"].get<std::string>(), ::testing::HasSubstr(":2:"));
  EXPECT_EQ(verdicts[2]["safe"], false);
}

}  // namespace
}  // namespace skyshield::cli
