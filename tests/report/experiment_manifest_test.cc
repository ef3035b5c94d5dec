// The run directory's manifest: round trip, and every malformed field refused with its path.
#include "report/experiment_manifest.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "util/input_error.h"

namespace skyshield::report {
namespace {

ExperimentManifest AManifest() {
  ExperimentManifest m;
  m.scenario_name = "canyon_small";
  m.created_utc = "2026-12-12T10:00:00Z";
  m.flights = {{config::ShieldMode::kRestrictive, 0, 1, "recordings/restrictive-1.skyrec"},
               {config::ShieldMode::kLearned, 0, 1, "recordings/learned-1.skyrec"}};
  return m;
}

std::string FieldOfError(const nlohmann::json& j) {
  try {
    ManifestFromJson(j);
  } catch (const util::InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(ExperimentManifestTest, RoundTripsThroughJsonAndFile) {
  const ExperimentManifest m = AManifest();
  const ExperimentManifest back = ManifestFromJson(ManifestToJson(m));
  EXPECT_EQ(back.scenario_name, m.scenario_name);
  EXPECT_EQ(back.created_utc, m.created_utc);
  ASSERT_EQ(back.flights.size(), 2u);
  EXPECT_EQ(back.flights[1].mode, config::ShieldMode::kLearned);
  EXPECT_EQ(back.flights[1].recording, "recordings/learned-1.skyrec");
  const std::string dir = ::testing::TempDir() + "/manifest_roundtrip";
  std::filesystem::create_directories(dir);
  WriteManifest(dir, m);
  EXPECT_EQ(ReadManifest(dir).flights[0].mode, config::ShieldMode::kRestrictive);
}

TEST(ExperimentManifestTest, RefusesMalformedFieldsNamingThem) {
  const nlohmann::json good = ManifestToJson(AManifest());
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return j;
  };
  EXPECT_EQ(FieldOfError(good), "(accepted)");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["format_version"] = 2; })), "format_version");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["extra"] = 1; })), "extra");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["timing"] = "fast"; })), "timing");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"] = nlohmann::json::array(); })), "flights");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][1]["mode"] = "relaxed"; })), "flights[1].mode");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][0]["seed"] = -1; })), "flights[0].seed");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][0]["seed"] = 1.5; })), "flights[0].seed");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][0]["recording"] = "/etc/passwd"; })), "flights[0].recording");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][0]["recording"] = "../x.skyrec"; })), "flights[0].recording");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["scenario_file"] = ""; })), "scenario_file");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j.erase("created_utc"); })), "created_utc");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["scenario_name"] = 3; })), "scenario_name");
  EXPECT_EQ(FieldOfError(nlohmann::json::array()), "<root>");
  EXPECT_EQ(FieldOfError(with([](auto& j) { j["flights"][1]["mode"] = "restrictive"; })), "flights[1]");  // two restrictive 0
  EXPECT_EQ(FieldOfError(with([](auto& j) {
              j["flights"][1]["index"] = 1;
              j["flights"][1]["recording"] = j["flights"][0]["recording"];
            })),
            "flights[1].recording");
}

TEST(ExperimentManifestTest, ReadManifestThrowsOnAMissingOrNonJsonFile) {
  // Both are bad input (exit 2 for `skyshield report`): the directory is not a run directory.
  const std::string dir = ::testing::TempDir() + "/manifest_bad";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir + "/manifest.json");
  EXPECT_THROW(ReadManifest(dir), util::InputError);
  std::ofstream(dir + "/manifest.json") << "{ not json";
  EXPECT_THROW(ReadManifest(dir), util::InputError);
  EXPECT_THROW(WriteManifest(dir + "/no/such/dir", AManifest()), std::runtime_error);
}

}  // namespace
}  // namespace skyshield::report
