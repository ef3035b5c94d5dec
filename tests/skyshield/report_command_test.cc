// `skyshield report` on synthetic run directories: the exit codes and messages of a run directory without a
// usable flight, without a manifest, with a manifest missing its fields and with a scenario copy that does not parse.
#include "skyshield/report_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "run_dir_checks.h"

namespace skyshield::cli {
namespace {

namespace fs = std::filesystem;

TEST(ReportCommandTest, BadRunDirectoriesAreClearErrors) {
  const std::string dir = testing::MakeSyntheticRunDirectory("report_command_bad");
  fs::remove(dir + "/recordings/learned-1.skyrec");
  fs::remove(dir + "/recordings/restrictive-1.skyrec");
  std::ostringstream out, err;
  EXPECT_EQ(RunReportCommand(dir, out, err), 1);
  EXPECT_NE(err.str().find("no usable flight"), std::string::npos) << err.str();
  fs::remove(dir + "/manifest.json");
  EXPECT_EQ(RunReportCommand(dir, out, err), 2);  // not a run directory
  std::ofstream(dir + "/manifest.json") << R"({"format_version": 1})";
  EXPECT_EQ(RunReportCommand(dir, out, err), 2);  // a manifest without its fields
  const std::string broken = testing::MakeSyntheticRunDirectory("report_command_bad_scenario");
  std::ofstream(broken + "/scenario.textproto") << "shield { horizon_steps: ";
  EXPECT_EQ(RunReportCommand(broken, out, err), 2);  // a scenario copy that does not parse
}

TEST(ReportCommandTest, AnUnusableOrDamagedRecordingIsReportedAndFailsTheCommand) {
  std::ostringstream out, err;
  const std::string whole = testing::MakeSyntheticRunDirectory("report_command_whole");
  EXPECT_EQ(RunReportCommand(whole, out, err), 0) << err.str();
  EXPECT_TRUE(err.str().empty()) << err.str();

  const std::string unusable = testing::MakeSyntheticRunDirectory("report_command_unusable");
  fs::remove(unusable + "/recordings/learned-1.skyrec");
  err.str("");
  EXPECT_EQ(RunReportCommand(unusable, out, err), 1);  // written, but one flight is missing from the measures
  EXPECT_TRUE(fs::exists(unusable + "/index.html"));
  EXPECT_NE(err.str().find("recordings/learned-1.skyrec not usable"), std::string::npos) << err.str();

  const std::string truncated = testing::MakeSyntheticRunDirectory("report_command_truncated");
  const std::string recording = truncated + "/recordings/learned-1.skyrec";
  fs::resize_file(recording, fs::file_size(recording) - 3);  // a run killed mid-write
  err.str("");
  EXPECT_EQ(RunReportCommand(truncated, out, err), 1);
  EXPECT_NE(err.str().find("recordings/learned-1.skyrec: recording truncated"), std::string::npos) << err.str();
}

TEST(ReportCommandTest, RecordingsAloneBecomeARunDirectory) {
  // An experiment's run directory without its manifest and scenario copy: what a recorder beside `skyshield up`
  // or docker-compose leaves. The synthetic recordings carry no scenario text, so one is written into each header.
  const std::string dir = testing::MakeSyntheticRunDirectory("report_command_adopt");
  fs::remove(dir + "/manifest.json");
  fs::remove(dir + "/scenario.textproto");
  std::ostringstream out, err;
  EXPECT_EQ(RunReportCommand(dir, {dir + "/recordings/learned-1.skyrec"}, out, err), 2);  // no scenario in its header
  EXPECT_NE(err.str().find("learned-1.skyrec"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir + "/manifest.json"));
  err.str("");
  EXPECT_EQ(RunReportCommand(dir, {"/etc/hostname"}, out, err), 2);  // outside the directory
  EXPECT_NE(err.str().find("outside the run directory"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace skyshield::cli
