#include "skyshield/dlu_command.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "synthetic_flight.h"

namespace skyshield::cli {
namespace {

std::string FlightCsv(int steps) {
  const auto f = learning::testing::SimulateSyntheticFlight(steps, 31);
  std::ostringstream os;
  os.precision(17);
  os << "x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,thrust_n,roll_rad,pitch_rad\n";
  for (size_t t = 0; t < f.states.size(); ++t) {
    for (int i = 0; i < 6; ++i) os << f.states[t](i) << ",";
    os << f.inputs[t](0) << "," << f.inputs[t](1) << "," << f.inputs[t](2) << "\n";
  }
  return os.str();
}

const char* kEnvelope[] = {"--worst-case-lower", "-0.001,-0.001,-0.001,-0.03,-0.03,-0.03",
                           "--worst-case-upper", "0.001,0.001,0.001,0.03,0.03,0.03"};

TEST(DluCommandTest, PrintsCoverageAndWidthsAsJson) {
  std::istringstream in(FlightCsv(800));
  std::ostringstream out, err;
  DluCommandOptions o;
  o.worst_case_lower = {-0.001, -0.001, -0.001, -0.03, -0.03, -0.03};
  o.worst_case_upper = {0.001, 0.001, 0.001, 0.03, 0.03, 0.03};
  ASSERT_EQ(RunDluCommand(o, in, out, err), 0) << err.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["rows"], 800);
  EXPECT_EQ(j["horizon"], 10);
  EXPECT_GT(j["steps_by_kind"]["LEARNED"].get<int>(), 600);
  for (const char* d : {"vx", "vy", "vz"}) {
    EXPECT_LT(j["dimensions"][d]["learned_mean_width"].get<double>(),
              j["dimensions"][d]["worst_case_width"].get<double>());
  }
  EXPECT_TRUE(err.str().empty());
}

TEST(DluCommandTest, MalformedCsvGivesExitTwoAndOneLineNamingLineAndColumn) {
  std::istringstream in("0,0,0,0,0,0,0.3,0,0\n0,0,0,0,oops,0,0.3,0,0\n");
  std::ostringstream out, err;
  EXPECT_EQ(RunDluCommand(DluCommandOptions{}, in, out, err), 2);
  EXPECT_EQ(err.str(), "skyshield dlu: <stdin>: line 2, column 5 (vy_mps): 'oops' is not a number\n");
  EXPECT_TRUE(out.str().empty());
}

TEST(DluCommandTest, BadConfigurationAndMissingFilesGiveExitTwo) {
  std::ostringstream out, err;
  std::istringstream empty("");
  DluCommandOptions o;
  o.horizon = 0;
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  EXPECT_NE(err.str().find("horizon"), std::string::npos) << err.str();
  o = {};
  o.worst_case_lower = {1, 2, 3};
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  o = {};
  o.input = "/nonexistent/flight.csv";
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  o = {};
  o.config_path = "/nonexistent/dlu.json";
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  const std::string cfg = ::testing::TempDir() + "/dlu_command_test.json";
  std::ofstream(cfg) << R"({"horizon": 5, "k_sigmaa": 2})";
  o.config_path = cfg;
  err.str("");
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  EXPECT_NE(err.str().find("k_sigmaa"), std::string::npos) << err.str();
  std::ofstream(cfg) << "{not json";
  err.str("");
  EXPECT_EQ(RunDluCommand(o, empty, out, err), 2);
  // The project's words, not the JSON library's.
  EXPECT_EQ(err.str().find("json.exception"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find(cfg + ": not valid JSON at line 1, column 3"), std::string::npos) << err.str();
  std::remove(cfg.c_str());
}

TEST(DluCommandTest, AnEmptyCsvADirectoryAndAMissingFileAreNamedAsSuch) {
  std::ostringstream out, err;
  std::istringstream empty("");
  EXPECT_EQ(RunDluCommand(DluCommandOptions{}, empty, out, err), 2);
  EXPECT_EQ(err.str(), "skyshield dlu: <stdin>: no data rows (the CSV is empty or has only a header)\n");
  EXPECT_TRUE(out.str().empty());
  DluCommandOptions o;
  o.input = ::testing::TempDir();
  err.str("");
  std::istringstream unused("");
  EXPECT_EQ(RunDluCommand(o, unused, out, err), 2);
  EXPECT_EQ(err.str(), "skyshield dlu: " + o.input + ": is a directory\n");
  o.input = "/nonexistent/flight.csv";
  err.str("");
  EXPECT_EQ(RunDluCommand(o, unused, out, err), 2);
  EXPECT_EQ(err.str(), "skyshield dlu: /nonexistent/flight.csv: does not exist\n");
}

TEST(DluCommandTest, SubcommandParsesOptionsAndConfigFileWithFlagsOverriding) {
  const std::string csv = ::testing::TempDir() + "/dlu_command_test.csv";
  const std::string cfg = ::testing::TempDir() + "/dlu_command_test_cfg.json";
  std::ofstream(csv) << FlightCsv(300);
  std::ofstream(cfg) << R"({"horizon": 4, "k_sigma": 2.0, "min_training_samples": 20})";
  CLI::App app;
  AddDluCommand(app);
  std::vector<std::string> args = {"dlu", "--input", csv, "--config", cfg, "--k", "2.5",
                                   "--restrictive"};
  for (const char* a : kEnvelope) args.emplace_back(a);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  testing::internal::CaptureStdout();
  int code = -1;
  try {
    app.parse(reversed);
  } catch (const CLI::RuntimeError& e) {
    code = e.get_exit_code();
  }
  const std::string printed = testing::internal::GetCapturedStdout();
  ASSERT_EQ(code, 0);
  const nlohmann::json j = nlohmann::json::parse(printed);
  EXPECT_EQ(j["horizon"], 4);
  EXPECT_EQ(j["k_sigma"], 2.5);
  EXPECT_EQ(j["restrictive"], true);
  EXPECT_EQ(j["steps_by_kind"]["WORST_CASE"], 299);
  EXPECT_DOUBLE_EQ(j["dimensions"]["vz"]["worst_case_width"].get<double>(), 0.06);
  std::remove(csv.c_str());
  std::remove(cfg.c_str());
}

TEST(DluCommandTest, WrongNumberOfEnvelopeValuesIsAParseError) {
  CLI::App app;
  AddDluCommand(app);
  std::vector<std::string> args = {"dlu", "--worst-case-lower", "1,2,3"};
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  EXPECT_THROW(app.parse(reversed), CLI::ParseError);
}

}  // namespace
}  // namespace skyshield::cli
