// The report from a run directory alone (DDS-free): synthetic recordings written in the recorder's format, read
// back through the report's loader, measures, figures (PNG decoded, SVG parsed) and a page that parses as XML
// with every link resolving; the page's escaping; the loader's validation.
#include "report/experiment_report.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dds/recording_codec.h"
#include "report/experiment_page.h"
#include "report/summary_json.h"
#include "run_dir_checks.h"
#include "synthetic_flight.h"

namespace skyshield::report {
namespace {

namespace fs = std::filesystem;
using testing::MakeSyntheticFlight;
using testing::SyntheticFlightSpec;
using dds::LoadValidatedRecording;
using testing::MakeSyntheticRunDirectory;
using testing::WriteSyntheticRecording;

TEST(ExperimentReportTest, WritesACompleteValidRunDirectoryFromRecordingsAlone) {
  const std::string dir = MakeSyntheticRunDirectory("report_complete");
  const ExperimentReport report = WriteExperimentReport(dir, LoadValidatedRecording);
  const nlohmann::json summary = testing::CheckRunDirectory(dir);
  EXPECT_EQ(summary, report.summary);
  EXPECT_DOUBLE_EQ(summary["modes"]["restrictive"]["canyon_safe_ratio"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(summary["modes"]["learned"]["canyon_safe_ratio"].get<double>(), 0.5);
  EXPECT_EQ(summary["modes"]["learned"]["training_steps"].get<int>(), 49);
  EXPECT_EQ(summary["modes"]["restrictive"]["training_steps"].get<int>(), 0);
  EXPECT_EQ(summary["modes"]["restrictive"]["skipped_training_steps"].get<int>(), 98);
  EXPECT_TRUE(summary["comparison"]["learned_over_restrictive"].is_null());  // restrictive 0: no ratio
  EXPECT_EQ(summary["flights"].size(), 2u);
  EXPECT_EQ(summary["flights"][0]["rejected_samples"].get<int>(), 0);
  // 2 flights + 2 heatmaps + training + the price of honesty, PNG and SVG each, summary.json and index.html.
  EXPECT_EQ(report.files.size(), 14u);
  // The price of honesty: the learned flight re-decided under the report's ten rules.
  EXPECT_EQ(report.price_of_honesty_flights, 1);
  EXPECT_EQ(summary["price_of_honesty"].size(), 10u);
  EXPECT_EQ(summary["price_of_honesty_source"]["mode"], "learned");
  EXPECT_EQ(summary["figures"]["price_of_honesty"], "figures/price_of_honesty");
}

TEST(ExperimentReportTest, FourModesAreReportedEverywhere) {
  const std::vector<config::ShieldMode> modes = {config::ShieldMode::kRestrictive, config::ShieldMode::kFixedBox,
                                                 config::ShieldMode::kLearned, config::ShieldMode::kLearnedCalibrated};
  const std::string dir = MakeSyntheticRunDirectory("report_four_modes", modes);
  const ExperimentReport report = WriteExperimentReport(dir, LoadValidatedRecording);
  const nlohmann::json summary = testing::CheckRunDirectory(dir);
  ASSERT_EQ(report.modes.size(), 4u);
  for (size_t i = 0; i < modes.size(); ++i) EXPECT_EQ(report.modes[i].mode, modes[i]);  // report order
  for (const char* mode : {"restrictive", "fixed_box", "learned", "learned_calibrated"}) {
    ASSERT_TRUE(summary["modes"].contains(mode)) << mode;
    EXPECT_EQ(summary["seeds"][mode], nlohmann::json::array({1})) << mode;
    EXPECT_TRUE(summary["figures"]["heatmaps"].contains(mode)) << mode;
    EXPECT_TRUE(summary["modes"][mode].contains("verdict_validity")) << mode;
  }
  // The bound rule: the scenario's for learned, CALIBRATED for learned_calibrated, none for the others.
  EXPECT_EQ(summary["modes"]["learned"]["bound_rule"], "PAPER_K3");
  EXPECT_EQ(summary["modes"]["learned_calibrated"]["bound_rule"], "CALIBRATED");
  EXPECT_TRUE(summary["modes"]["fixed_box"]["bound_rule"].is_null());
  EXPECT_TRUE(summary["modes"]["restrictive"]["bound_rule"].is_null());
  // Every mode against both baselines: the restrictive ratio is 0 here (no quotient), the fixed box's 0.5.
  const nlohmann::json& c = summary["comparison"];
  for (const char* mode : {"fixed_box", "learned", "learned_calibrated"}) {
    ASSERT_TRUE(c["over_restrictive"].contains(mode)) << mode;
    EXPECT_TRUE(c["over_restrictive"][mode].is_null()) << mode;
  }
  EXPECT_DOUBLE_EQ(c["over_fixed_box"]["learned"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(c["over_fixed_box"]["learned_calibrated"].get<double>(), 1.0);
  EXPECT_FALSE(c["over_fixed_box"].contains("fixed_box"));
  EXPECT_DOUBLE_EQ(c["learned_over_fixed_box"].get<double>(), 1.0);
  // Only the learned mode's flights are re-decided.
  EXPECT_EQ(summary["price_of_honesty_source"]["flights"], 1);
  // The page: a column per mode with its label, the heatmaps, the comparison and the price of honesty.
  std::ifstream in(dir + "/index.html");
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  for (const char* header : {"<th>restrictive</th>", "<th>fixed box</th>", "<th>learned</th>", "<th>learned, calibrated</th>"}) {
    EXPECT_NE(page.find(header), std::string::npos) << header;
  }
  EXPECT_NE(page.find("figures/safe_ratio_learned_calibrated.png"), std::string::npos);
  EXPECT_NE(page.find("figures/safe_ratio_fixed_box.png"), std::string::npos);
  EXPECT_NE(page.find("learned, calibrated over restrictive: n/a, over fixed box: 1.00×"), std::string::npos);
  EXPECT_NE(page.find("The price of honesty"), std::string::npos);
  EXPECT_NE(page.find("figures/price_of_honesty.png"), std::string::npos);
  EXPECT_NE(page.find("DLU μ̂ ± 3σ̂"), std::string::npos);
}

TEST(ExperimentReportTest, RegeneratingGivesTheSameSummaryAndPage) {
  const std::string dir = MakeSyntheticRunDirectory("report_twice");
  const ExperimentReport first = WriteExperimentReport(dir, LoadValidatedRecording);
  std::ifstream page_in(dir + "/index.html");
  const std::string page((std::istreambuf_iterator<char>(page_in)), {});
  const ExperimentReport second = WriteExperimentReport(dir, LoadValidatedRecording);
  EXPECT_EQ(first.summary, second.summary);
  EXPECT_EQ(RenderExperimentPage(second.summary), page);
}

TEST(ExperimentReportTest, TheLoaderCountsAndDropsInvalidSamples) {
  const std::string dir = MakeSyntheticRunDirectory("report_invalid");
  const config::Scenario scenario = testing::SmallCanyon();
  std::vector<loop::TimedSample> samples = MakeSyntheticFlight(SyntheticFlightSpec{}, scenario);
  int poisoned = 0;
  for (loop::TimedSample& t : samples) {
    if (auto* c = std::get_if<loop::CommandSample>(&t.sample); c && c->state_seq % 10 == 3) {
      c->u(0) = 1e3;  // thrust far outside U
      ++poisoned;
    }
  }
  WriteSyntheticRecording(dir + "/recordings/learned-1.skyrec", samples, config::ShieldMode::kLearned);
  const metrics::LoadedRecording loaded = LoadValidatedRecording(dir + "/recordings/learned-1.skyrec", scenario);
  EXPECT_EQ(loaded.rejected, static_cast<uint64_t>(poisoned));
  EXPECT_EQ(loaded.undecodable, 0u);
  const nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  EXPECT_EQ(summary["flights"][1]["rejected_samples"].get<int>(), poisoned);
  EXPECT_EQ(summary["modes"]["learned"]["verdicts"].get<int>(), 99 - poisoned);
}

TEST(ExperimentReportTest, AnUnusableFlightIsListedAndLeftOutTheOthersAreReported) {
  const std::string dir = MakeSyntheticRunDirectory("report_unusable");
  fs::remove(dir + "/recordings/learned-1.skyrec");
  const nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  testing::CheckRunDirectory(dir);
  EXPECT_TRUE(summary["modes"].contains("restrictive"));
  EXPECT_FALSE(summary["modes"].contains("learned"));
  ASSERT_EQ(summary["flights"].size(), 2u);
  EXPECT_FALSE(summary["flights"][1]["usable"].get<bool>());
  EXPECT_NE(summary["flights"][1]["problem"].get<std::string>().find("learned-1.skyrec"), std::string::npos);
}

TEST(ExperimentReportTest, ARecordingWhoseHeaderDisagreesWithTheManifestIsNotUsed) {
  const std::string dir = MakeSyntheticRunDirectory("report_swapped");
  const config::Scenario scenario = testing::SmallCanyon();
  // The learned slot holds a restrictive flight (e.g. a recording copied over the wrong one).
  WriteSyntheticRecording(dir + "/recordings/learned-1.skyrec", MakeSyntheticFlight(SyntheticFlightSpec{}, scenario), config::ShieldMode::kRestrictive);
  nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  EXPECT_FALSE(summary["flights"][1]["usable"].get<bool>());
  EXPECT_NE(summary["flights"][1]["problem"].get<std::string>().find("mode restrictive"), std::string::npos);
  WriteSyntheticRecording(dir + "/recordings/learned-1.skyrec", MakeSyntheticFlight(SyntheticFlightSpec{}, scenario), config::ShieldMode::kLearned, 2);
  summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  EXPECT_NE(summary["flights"][1]["problem"].get<std::string>().find("seed 2"), std::string::npos);
}

TEST(ExperimentReportTest, SamplesOfAnotherDroneAreRejectedNotMixedIn) {
  const std::string dir = MakeSyntheticRunDirectory("report_foreign");
  const config::Scenario scenario = testing::SmallCanyon();
  SyntheticFlightSpec other;
  other.drone_id = "cf9";
  other.safe = [](int) { return false; };
  std::vector<loop::TimedSample> samples = MakeSyntheticFlight(other, scenario);  // cf9 first, then cf1
  const std::vector<loop::TimedSample> mine = MakeSyntheticFlight(SyntheticFlightSpec{}, scenario);
  samples.insert(samples.end(), mine.begin(), mine.end());
  WriteSyntheticRecording(dir + "/recordings/learned-1.skyrec", samples, config::ShieldMode::kLearned);
  const metrics::LoadedRecording loaded = LoadValidatedRecording(dir + "/recordings/learned-1.skyrec", scenario);
  EXPECT_EQ(loaded.rejected, samples.size() - mine.size());
  const nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  EXPECT_DOUBLE_EQ(summary["modes"]["learned"]["canyon_safe_ratio"].get<double>(), 1.0);  // cf1's verdicts only
}

TEST(ExperimentReportTest, BadRunDirectoriesAreClearErrors) {
  const std::string dir = MakeSyntheticRunDirectory("report_bad");
  fs::remove(dir + "/recordings/learned-1.skyrec");
  fs::remove(dir + "/recordings/restrictive-1.skyrec");
  EXPECT_THROW(WriteExperimentReport(dir, LoadValidatedRecording), std::runtime_error);  // no usable flight
  // The exit codes of `skyshield report` on the same run directories: tests/skyshield/report_command_test.cc.
}

TEST(ExperimentPageTest, ComparesWithThePaperOnlyForThePapersCanyonAndExplainsNotApplicable) {
  const std::string dir = MakeSyntheticRunDirectory("report_page_paper");
  nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  ASSERT_EQ(summary["scenario"], "canyon_small");
  std::string page = RenderExperimentPage(summary);
  EXPECT_EQ(page.find("paper, same measure"), std::string::npos);
  EXPECT_NE(page.find("This is not the paper's canyon (scenario canyon_small)"), std::string::npos);
  summary["scenario"] = "canyon";
  page = RenderExperimentPage(summary);
  EXPECT_NE(page.find("paper, same measure"), std::string::npos);
  EXPECT_EQ(page.find("not the paper's canyon"), std::string::npos);
  // An undefined quotient and an empty region are explained, not just printed as n/a.
  summary["comparison"]["learned_over_restrictive"] = nullptr;
  summary["modes"]["learned"]["canyon_safe_ratio"] = nullptr;
  page = RenderExperimentPage(summary);
  EXPECT_NE(page.find("the restrictive ratio is 0 or missing"), std::string::npos);
  EXPECT_NE(page.find("no verdict of that mode fell into the evaluation region"), std::string::npos);
}

TEST(ExperimentPageTest, EscapesEverythingItQuotes) {
  EXPECT_EQ(HtmlEscape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  const std::string dir = MakeSyntheticRunDirectory("report_escape");
  nlohmann::json summary = WriteExperimentReport(dir, LoadValidatedRecording).summary;
  summary["scenario"] = "<script>alert(1)</script>";
  const std::string page = RenderExperimentPage(summary);
  EXPECT_EQ(page.find("<script>"), std::string::npos);
  EXPECT_NE(page.find("&lt;script&gt;"), std::string::npos);
}

TEST(ExperimentReportTest, MachineDependentKeysAreRemovedAtAnyDepth) {
  const nlohmann::json j = {{"created_utc", "x"},
                            {"modes", {{"learned", {{"verify_time_us_p50", 1.0}, {"loop_latency_ms_p99", 2.0}, {"collisions", 0}}}}},
                            {"flights", {{{"verify_time_us_p99", 3.0}, {"seed", 1}}}}};
  const nlohmann::json expected = {{"modes", {{"learned", {{"collisions", 0}}}}}, {"flights", {{{"seed", 1}}}}};
  EXPECT_EQ(WithoutMachineDependentKeys(j), expected);
}

}  // namespace
}  // namespace skyshield::report
