#include "skyshield/fly_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario_loader.h"
#include "skyshield/exit_codes.h"

namespace skyshield::cli {
namespace {

const std::string kScenarios = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/";
const std::string kSmall = kScenarios + "canyon_small.textproto";

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/fly_command_test_" + name;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result RunFly(const FlyCommandOptions& options) {
  std::ostringstream out, err;
  const int code = RunFlyCommand(options, out, err);
  return {code, out.str(), err.str()};
}

FlyCommandOptions Options(const std::string& scenario) {
  FlyCommandOptions o;
  o.scenario_path = scenario;
  return o;
}

TEST(FlyCommandTest, FliesTheSmallCanyonAndPrintsTheSummary) {
  const Result r = RunFly(Options(kSmall));
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("scenario"), "canyon_small");
  EXPECT_EQ(j.at("controller"), "lqr");
  EXPECT_EQ(j.at("seed"), 1);  // the scenario's seeds.simulation
  EXPECT_EQ(j.at("completed"), true);
  EXPECT_EQ(j.at("collided"), false);
  EXPECT_GT(j.at("min_clearance_m").get<double>(), 0.01);
  EXPECT_GT(j.at("duration_s").get<double>(), 10.0);
  EXPECT_LT(j.at("tracking_error_m").get<double>(), 0.1);
  EXPECT_EQ(j.at("envelope").at("outside_steps"), 0);
  EXPECT_EQ(j.at("disturbance").at("narrow_to_open_ratio").size(), 3u);
}

TEST(FlyCommandTest, SeedOptionChangesTheFlight) {
  FlyCommandOptions o = Options(kSmall);
  o.seed = 5;
  const Result a = RunFly(o);
  ASSERT_EQ(a.code, kExitOk) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out).at("seed"), 5);
  EXPECT_NE(nlohmann::json::parse(a.out).at("tracking_error_m"),
            nlohmann::json::parse(RunFly(Options(kSmall)).out).at("tracking_error_m"));
}

TEST(FlyCommandTest, WritesATraceWithOneRowPerStep) {
  FlyCommandOptions o = Options(kSmall);
  o.trace_path = TempPath("trace.csv");
  const Result r = RunFly(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  std::ifstream trace(o.trace_path);
  std::string line;
  ASSERT_TRUE(std::getline(trace, line));
  EXPECT_EQ(line, kFlyTraceHeader);
  const auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  const long header_columns = columns(line);
  EXPECT_EQ(header_columns, 47);  // ... ground_contact, then meas_ and true_ roll and pitch
  long rows = 0;
  while (std::getline(trace, line)) {
    EXPECT_EQ(columns(line), header_columns) << line;
    ++rows;
  }
  EXPECT_EQ(rows, nlohmann::json::parse(r.out).at("steps").get<long>());
}

TEST(FlyCommandTest, CalibrationPrintsAnEnvelopeBlockThatLoadsBack) {
  FlyCommandOptions o = Options(kSmall);
  o.calibrate_envelope_flights = 3;
  o.seed = 1000;
  const Result r = RunFly(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("worst_case_envelope {"), std::string::npos);
  EXPECT_NE(r.out.find("calibration_seeds: [1000, 1001, 1002]"), std::string::npos);
  // Pasted in place of the scenario's block, it loads.
  std::string text = ReadFile(kSmall);
  text = text.substr(0, text.find("# Regenerate:")) + r.out;
  // The cut dropped the fixed box too (it must be recalibrated inside a new envelope), so the experiment's
  // FIXED_BOX mode goes with it.
  const std::string fixed_box_mode = "SHIELD_MODE_FIXED_BOX, ";
  ASSERT_NE(text.find(fixed_box_mode), std::string::npos);
  text.erase(text.find(fixed_box_mode), fixed_box_mode.size());
  const config::Scenario s = config::ParseScenario(text, "pasted");
  EXPECT_EQ(s.envelope_provenance.calibration_seeds.size(), 3u);
  EXPECT_GT(s.worst_case_envelope.upper(4), 0.01);
}

TEST(FlyCommandTest, CalibrationWorksWithoutAnEnvelopeInTheFile) {
  std::string text = ReadFile(kSmall);
  text = text.substr(0, text.find("# Regenerate:"));
  FlyCommandOptions o = Options(WriteTemp("no_envelope.textproto", text));
  EXPECT_EQ(RunFly(o).code, kExitBadInput);  // a flight needs the envelope
  o.calibrate_envelope_flights = 1;
  EXPECT_EQ(RunFly(o).code, kExitOk);
}

TEST(FlyCommandTest, SyntaxErrorIsBadInputWithLineAndColumn) {
  const std::string path = WriteTemp("typo.textproto", "name: \"x\"\nworld { wals { } }\n");
  const Result r = RunFly(Options(path));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find(path + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wals"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(FlyCommandTest, InvalidFieldIsBadInputNamingTheFieldPath) {
  std::string text = ReadFile(kSmall);
  text.replace(text.find("mass_kg: 0.032"), 14, "mass_kg: -1");
  const Result r = RunFly(Options(WriteTemp("bad_mass.textproto", text)));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("drone.mass_kg"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(FlyCommandTest, MissingFileUnknownControllerAndUnwritableTraceAreBadInput) {
  EXPECT_EQ(RunFly(Options(kScenarios + "no_such.textproto")).code, kExitBadInput);
  FlyCommandOptions o = Options(kSmall);
  o.controller = "mpc";
  EXPECT_EQ(RunFly(o).code, kExitBadInput);
  o = Options(kSmall);
  o.trace_path = "/nonexistent-dir/trace.csv";
  EXPECT_EQ(RunFly(o).code, kExitBadInput);
}

TEST(FlyCommandTest, AFlightThatDoesNotCompleteIsAFailure) {
  std::string text = ReadFile(kSmall);
  text.replace(text.find("max_duration_s: 120"), 19, "max_duration_s: 5");
  const Result r = RunFly(Options(WriteTemp("short.textproto", text)));
  EXPECT_EQ(r.code, kExitFailure);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("completed"), false);
  EXPECT_EQ(j.at("timed_out"), true);
}

TEST(FlyCommandTest, RegistersTheSubcommandOnTheCli) {
  CLI::App app;
  AddFlyCommand(app);
  const std::string arg0 = "skyshield", arg1 = "fly", arg2 = "--scenario";
  std::vector<const char*> argv = {arg0.c_str(),   arg1.c_str(),   arg2.c_str(),
                                   kSmall.c_str(), "--controller", "pid"};
  EXPECT_THROW(app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data())),
               CLI::ValidationError);
  CLI::App app2;
  AddFlyCommand(app2);
  argv = {arg0.c_str(), arg1.c_str()};  // --scenario is required
  EXPECT_THROW(app2.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data())),
               CLI::RequiredError);
}

}  // namespace
}  // namespace skyshield::cli
