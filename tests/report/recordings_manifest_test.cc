// A run directory made from recordings alone (`skyshield report DIR --recordings ...`): the manifest from the
// headers, every inconsistency refused with the recording named, and the report written from it.
#include "report/recordings_manifest.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "dds/recording_codec.h"
#include "synthetic_flight.h"
#include "recording/recording_format.h"
#include "report/experiment_report.h"
#include "run_dir_checks.h"
#include "util/input_error.h"

namespace skyshield::report {
namespace {

namespace fs = std::filesystem;

std::string SmallCanyonText() {
  std::ifstream in(testing::SmallCanyonPath());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

recording::proto::RecordingHeader Header(config::ShieldMode mode, uint64_t seed, int64_t start_ns,
                                         const std::string& scenario_text = SmallCanyonText()) {
  recording::proto::RecordingHeader h;
  h.set_scenario_name("canyon_small");
  h.set_scenario_text(scenario_text);
  h.set_mode(recording::ShieldModeFromName(config::ShieldModeName(mode)));
  h.set_seed(seed);
  h.set_drone_id("cf1");
  h.set_start_time_ns(start_ns);
  h.set_timing(recording::proto::TIMING_MODE_LOCKSTEP);
  return h;
}

std::string FieldOfError(const std::vector<AdoptedRecording>& recordings) {
  try {
    ManifestFromRecordings(recordings);
  } catch (const util::InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(RecordingsManifestTest, FlightsAreNumberedPerModeInOrderOfStart) {
  const int64_t t0 = 1797000000000000000;  // 2026-12-11T14:40:00Z
  const std::vector<AdoptedRecording> recordings = {
      {"b.skyrec", Header(config::ShieldMode::kLearned, 7, t0 + 20)},
      {"./a.skyrec", Header(config::ShieldMode::kLearned, 3, t0 + 10)},
      {"sub/c.skyrec", Header(config::ShieldMode::kRestrictive, 3, t0)},
  };
  const ExperimentManifest m = ManifestFromRecordings(recordings);
  EXPECT_EQ(m.scenario_name, "canyon_small");
  EXPECT_EQ(m.timing, "lockstep");
  EXPECT_EQ(m.created_utc, "2026-12-11T14:40:00Z");
  ASSERT_EQ(m.flights.size(), 3u);
  EXPECT_EQ(m.flights[0].recording, "sub/c.skyrec");
  EXPECT_EQ(m.flights[0].mode, config::ShieldMode::kRestrictive);
  EXPECT_EQ(m.flights[0].index, 0);
  EXPECT_EQ(m.flights[1].recording, "a.skyrec");
  EXPECT_EQ(m.flights[1].index, 0);
  EXPECT_EQ(m.flights[1].seed, 3u);
  EXPECT_EQ(m.flights[2].recording, "b.skyrec");
  EXPECT_EQ(m.flights[2].index, 1);
  EXPECT_EQ(m.flights[2].seed, 7u);
  // What the manifest reader accepts.
  EXPECT_NO_THROW(ManifestFromJson(ManifestToJson(m)));
}

TEST(RecordingsManifestTest, RefusesWhatAReportCannotCompare) {
  const auto learned = Header(config::ShieldMode::kLearned, 1, 0);
  EXPECT_EQ(FieldOfError({}), "recordings");
  EXPECT_EQ(FieldOfError({{"/abs.skyrec", learned}}), "/abs.skyrec");
  EXPECT_EQ(FieldOfError({{"../out.skyrec", learned}}), "../out.skyrec");
  EXPECT_EQ(FieldOfError({{"a.skyrec", learned}, {"./a.skyrec", learned}}), "./a.skyrec");
  auto no_mode = learned;
  no_mode.set_mode(recording::proto::SHIELD_MODE_UNSPECIFIED);
  EXPECT_EQ(FieldOfError({{"a.skyrec", no_mode}}), "a.skyrec");
  EXPECT_EQ(FieldOfError({{"a.skyrec", learned}, {"b.skyrec", Header(config::ShieldMode::kLearned, 2, 1, "name: \"other\"")}}),
            "b.skyrec");
  EXPECT_EQ(FieldOfError({{"a.skyrec", Header(config::ShieldMode::kLearned, 1, 0, "")}}), "a.skyrec");
  auto real_time = learned;
  real_time.set_timing(recording::proto::TIMING_MODE_REAL_TIME);
  EXPECT_EQ(FieldOfError({{"a.skyrec", learned}, {"b.skyrec", real_time}}), "b.skyrec");
  EXPECT_EQ(FieldOfError({{"a.skyrec", learned}, {"b.skyrec", Header(config::ShieldMode::kRestrictive, 1, 1)}}), "(accepted)");
}

TEST(RecordingsManifestTest, AdoptedRecordingsGiveTheSameReportAsAnExperimentsRunDirectory) {
  const fs::path dir = fs::path(::testing::TempDir()) / "adopted_recordings";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const config::Scenario scenario = testing::SmallCanyon();
  testing::SyntheticFlightSpec spec;
  spec.safe = [](int k) { return k % 2 == 0; };
  spec.trained = [](int k) { return k % 2 == 1; };
  testing::WriteSyntheticRecording((dir / "flight.skyrec").string(), testing::MakeSyntheticFlight(spec, scenario),
                                   Header(config::ShieldMode::kLearned, 1, 1797000000000000000));

  const ExperimentManifest adopted = AdoptRecordings(dir.string(), {(dir / "flight.skyrec").string()});
  ASSERT_EQ(adopted.flights.size(), 1u);
  EXPECT_EQ(ReadManifest(dir.string()).flights.at(0).recording, "flight.skyrec");
  const ExperimentReport report = WriteExperimentReport(dir.string(), dds::LoadValidatedRecording);
  const nlohmann::json summary = testing::CheckRunDirectory(dir.string());
  ASSERT_EQ(report.flights.size(), 1u);
  EXPECT_TRUE(report.flights[0].usable()) << report.flights[0].problem;
  ASSERT_TRUE(summary["modes"].contains("learned"));
  // As the same flight in an experiment's run directory (experiment_report_test).
  EXPECT_DOUBLE_EQ(summary["modes"]["learned"]["canyon_safe_ratio"].get<double>(), 0.5);
  EXPECT_EQ(summary["modes"]["learned"]["training_steps"].get<int>(), 49);

  // A second adoption of the same directory is refused: it is a run directory now.
  try {
    AdoptRecordings(dir.string(), {(dir / "flight.skyrec").string()});
    ADD_FAILURE() << "a directory with a manifest was adopted again";
  } catch (const util::InputError& e) {
    EXPECT_NE(std::string(e.field()).find("manifest.json"), std::string::npos);
  }
}

TEST(RecordingsManifestTest, AdoptionRefusesFilesOutsideTheDirectoryOrNotRecordings) {
  const fs::path dir = fs::path(::testing::TempDir()) / "adopt_refused";
  fs::remove_all(dir);
  fs::create_directories(dir / "run");
  testing::WriteSyntheticRecording((dir / "outside.skyrec").string(), {}, Header(config::ShieldMode::kLearned, 1, 0));
  std::ofstream(dir / "run" / "junk.skyrec") << "not a recording";
  EXPECT_THROW(AdoptRecordings((dir / "run").string(), {(dir / "outside.skyrec").string()}), util::InputError);
  EXPECT_THROW(AdoptRecordings((dir / "run").string(), {(dir / "run" / "junk.skyrec").string()}), util::InputError);
  EXPECT_THROW(AdoptRecordings((dir / "run").string(), {(dir / "run" / "absent.skyrec").string()}), util::InputError);
  EXPECT_FALSE(fs::exists(dir / "run" / "manifest.json"));
}

}  // namespace
}  // namespace skyshield::report
