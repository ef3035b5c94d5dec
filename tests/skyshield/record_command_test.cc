// `skyshield record` refuses bad input with exit code 2 before it touches DDS.
#include "skyshield/record_command.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace skyshield::cli {
namespace {

std::string TempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "skyshield_record_" + info->test_suite_name() + "_" + info->name() + "_" + suffix;
}

RecordOptions Valid() {
  RecordOptions o;
  o.scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon.textproto";
  o.out_path = TempPath("out.rec");
  o.duration_s = 0.1;
  return o;
}

int Record(const RecordOptions& options, std::string* err_text) {
  std::ostringstream out, err;
  const int code = RunRecordCommand(options, out, err, std::make_shared<util::EventLoop>());
  *err_text = err.str();
  return code;
}

TEST(RecordCommandTest, MissingScenarioExitsWithTwo) {
  RecordOptions o = Valid();
  o.scenario_path = "/nonexistent-directory/s.textproto";
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_NE(err.find("cannot read"), std::string::npos) << err;
}

TEST(RecordCommandTest, InvalidScenarioExitsWithTwo) {
  RecordOptions o = Valid();
  o.scenario_path = TempPath("bad.textproto");
  {
    std::ofstream f(o.scenario_path);
    f << "name: \"x\"\nwals { }\n";
  }
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_NE(err.find("wals"), std::string::npos) << err;
  std::remove(o.scenario_path.c_str());
}

TEST(RecordCommandTest, UnknownModeExitsWithTwo) {
  RecordOptions o = Valid();
  o.mode = "reckless";
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_NE(err.find("reckless"), std::string::npos) << err;
}

TEST(RecordCommandTest, UnknownQosExitsWithTwo) {
  RecordOptions o = Valid();
  o.qos = "no_such_profile_file";
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_FALSE(err.empty());
}

TEST(RecordCommandTest, NonPositiveDurationExitsWithTwo) {
  RecordOptions o = Valid();
  o.duration_s = 0.0;
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_NE(err.find("--duration-s"), std::string::npos) << err;
}

TEST(RecordCommandTest, UncreatableOutputExitsWithTwo) {
  RecordOptions o = Valid();
  o.out_path = "/nonexistent-directory/out.rec";
  std::string err;
  EXPECT_EQ(Record(o, &err), 2);
  EXPECT_NE(err.find("cannot create recording"), std::string::npos) << err;
}

}  // namespace
}  // namespace skyshield::cli
