// `skyshield experiment` and `skyshield report` as a user runs them: the real executable, the five services as
// processes, real DDS on loopback in a domain of the test's own. The small canyon, one flight per mode.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domain_lease.h"
#include "report/summary_json.h"
#include "run_dir_checks.h"

namespace skyshield::cli {
namespace {

namespace fs = std::filesystem;

const std::string kSkyshield = std::string(SKYSHIELD_SERVICES_DIR) + "/skyshield/skyshield";
const std::string kSmallCanyon = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";

/// Runs the command line, its output into `log`; returns the exit code.
int RunSkyshield(const std::string& args, const std::string& log) {
  const int status = std::system((kSkyshield + " " + args + " >" + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// The small canyon's experiment modes (the default experiment's four).
const std::string kFourModes =
    "modes: [SHIELD_MODE_RESTRICTIVE, SHIELD_MODE_FIXED_BOX, SHIELD_MODE_LEARNED, SHIELD_MODE_LEARNED_CALIBRATED]";

/// The small canyon with its experiment modes replaced by `modes` (e.g. "modes: [SHIELD_MODE_LEARNED]").
std::string SmallCanyonWithModes(const std::string& modes) {
  std::string text = Slurp(kSmallCanyon);
  const size_t at = text.find(kFourModes);
  EXPECT_NE(at, std::string::npos) << "the small canyon does not fly the four modes";
  if (at != std::string::npos) text.replace(at, kFourModes.size(), modes);
  return text;
}

class ExperimentCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("experiment_" + std::to_string(lease_.id()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  /// One flight per mode of the small canyon, restrictive and learned only (the four modes' wall time is the
  /// README's; the other modes have tests of their own below).
  std::string Experiment(const std::string& out_name, int* exit_code, const std::string& extra = "") {
    const std::string out = (root_ / out_name).string();
    const std::string log = out + ".log";
    const std::string scenario = (root_ / "two_modes.textproto").string();
    if (!fs::exists(scenario)) std::ofstream(scenario) << SmallCanyonWithModes("modes: [SHIELD_MODE_RESTRICTIVE, SHIELD_MODE_LEARNED]");
    *exit_code = RunSkyshield("experiment --scenario " + scenario + " --flights 1 --seed 3 --no-progress --domain " +
                         std::to_string(lease_.id()) + " --out " + out + " " + extra,
                     log);
    return out;
  }

  skyshield::testing::DomainLease lease_;
  fs::path root_;
};

TEST_F(ExperimentCommandTest, ShortExperimentWritesACompleteRunAndTheSameSeedGivesTheSameSummary) {
  int code = -1;
  const std::string a = Experiment("a", &code);
  ASSERT_EQ(code, 0) << Slurp(a + ".log");
  const nlohmann::json summary_a = testing::CheckRunDirectory(a);
  EXPECT_EQ(summary_a["scenario"], "canyon_small");
  EXPECT_EQ(summary_a["modes"].size(), 2u);
  EXPECT_EQ(summary_a["seeds"]["restrictive"], nlohmann::json::array({3}));
  EXPECT_EQ(summary_a["seeds"]["learned"], nlohmann::json::array({3}));
  for (const char* mode : {"restrictive", "learned"}) {
    const nlohmann::json& m = summary_a["modes"][mode];
    EXPECT_EQ(m["flights"], 1) << mode;
    EXPECT_EQ(m["completed"], 1) << mode;
    EXPECT_EQ(m["collisions"], 0) << mode;
    EXPECT_GT(m["verdicts"].get<int>(), 500) << mode;
    EXPECT_GT(m["canyon"]["nonempty_cells"].get<int>(), 10) << mode;
    EXPECT_TRUE(fs::exists(fs::path(a) / ("recordings/" + std::string(mode) + "-1.skyrec")));
  }
  // Restrictive: the worst-case bounds; every proposal it replaces is a training step skipped.
  EXPECT_EQ(summary_a["modes"]["restrictive"]["coverage"].get<double>(), 1.0);
  // The learned mode has safe verdicts whose windows closed inside the flight: its validity is a share.
  const nlohmann::json& learned_validity = summary_a["modes"]["learned"]["verdict_validity_detail"]["whole_flight"];
  EXPECT_GT(learned_validity["valid"].get<long long>() + learned_validity["invalid"].get<long long>(), 0);
  ASSERT_TRUE(summary_a["modes"]["learned"]["verdict_validity"].is_number());
  EXPECT_GE(summary_a["modes"]["learned"]["verdict_validity"].get<double>(), 0.0);
  EXPECT_LE(summary_a["modes"]["learned"]["verdict_validity"].get<double>(), 1.0);
  EXPECT_GE(summary_a["modes"]["learned"]["training_steps"].get<int>(), summary_a["modes"]["restrictive"]["training_steps"].get<int>());
  // The price of honesty: the learned flight re-decided under the report's rules; DLU k = 3 is the rule it flew
  // (PAPER_K3), so it re-makes the live verifier's verdicts.
  const nlohmann::json& price = summary_a["price_of_honesty"];
  ASSERT_EQ(price.size(), 10u) << summary_a.dump();
  EXPECT_EQ(summary_a["price_of_honesty_source"]["flights"], 1);
  bool found_k3 = false;
  for (const nlohmann::json& p : price) {
    if (p["rule"] == "dlu_k" && p["parameter"] == 3.0) {
      found_k3 = true;
      EXPECT_EQ(p["agree_with_recorded"], 1.0) << p.dump();
      EXPECT_EQ(p["verdicts"], summary_a["modes"]["learned"]["verdicts"]) << p.dump();
      EXPECT_NEAR(p["safe_share"].get<double>(), summary_a["modes"]["learned"]["safe_share"].get<double>(), 1e-12) << p.dump();
    }
  }
  EXPECT_TRUE(found_k3);
  EXPECT_TRUE(fs::exists(fs::path(a) / "figures/price_of_honesty.png"));
  EXPECT_NE(Slurp(a + ".log").find("price of honesty: 1 learned flight(s) re-decided under 10 bound rules"), std::string::npos)
      << Slurp(a + ".log");

  // Lockstep: the same seeds fly the same flights, so every measure but the machine's timing agrees.
  const std::string b = Experiment("b", &code);
  ASSERT_EQ(code, 0) << Slurp(b + ".log");
  const nlohmann::json summary_b = testing::CheckRunDirectory(b);
  const nlohmann::json flat_a = report::WithoutMachineDependentKeys(summary_a).flatten();
  const nlohmann::json flat_b = report::WithoutMachineDependentKeys(summary_b).flatten();
  for (const auto& [key, value] : flat_a.items()) {
    EXPECT_EQ(value, flat_b.value(key, nlohmann::json())) << key;
  }
  EXPECT_EQ(flat_a.size(), flat_b.size());

  // `skyshield report` regenerates everything from the run directory alone: the same summary, timing included.
  fs::remove(fs::path(a) / "summary.json");
  fs::remove_all(fs::path(a) / "figures");
  fs::remove(fs::path(a) / "index.html");
  ASSERT_EQ(RunSkyshield("report " + a, a + ".report.log"), 0) << Slurp(a + ".report.log");
  EXPECT_EQ(testing::CheckRunDirectory(a), summary_a);
}

TEST_F(ExperimentCommandTest, TheCalibratedModeFliesTheCalibratedRuleBesideTheLearnedModesPaperRule) {
  // The small canyon (bound_rule PAPER_K3) with the learned and learned_calibrated modes: the predictor of the
  // learned flight uses the scenario's rule, that of the calibrated flight CALIBRATED, and the report says so.
  const std::string text = SmallCanyonWithModes("modes: [SHIELD_MODE_LEARNED, SHIELD_MODE_LEARNED_CALIBRATED]");
  ASSERT_NE(text.find("bound_rule: PAPER_K3"), std::string::npos);
  const std::string scenario = (root_ / "calibrated.textproto").string();
  std::ofstream(scenario) << text;
  const std::string out = (root_ / "calibrated").string();
  const int code = RunSkyshield("experiment --scenario " + scenario + " --flights 1 --seed 3 --no-progress --domain " +
                                    std::to_string(lease_.id()) + " --out " + out,
                                out + ".log");
  ASSERT_EQ(code, 0) << Slurp(out + ".log");
  const nlohmann::json summary = testing::CheckRunDirectory(out);
  ASSERT_TRUE(summary["modes"].contains("learned"));
  ASSERT_TRUE(summary["modes"].contains("learned_calibrated"));
  EXPECT_FALSE(summary["modes"].contains("restrictive"));
  EXPECT_EQ(summary["modes"]["learned"]["bound_rule"], "PAPER_K3");
  EXPECT_EQ(summary["modes"]["learned_calibrated"]["bound_rule"], "CALIBRATED");
  EXPECT_EQ(summary["seeds"]["learned_calibrated"], nlohmann::json::array({3}));
  EXPECT_NE(Slurp(out + ".log").find("learned (PAPER_K3)"), std::string::npos) << Slurp(out + ".log");
  EXPECT_NE(Slurp(out + ".log").find("learned_calibrated (CALIBRATED)"), std::string::npos) << Slurp(out + ".log");
  EXPECT_NE(Slurp(out + "/logs/learned-1/disturbance_predictor.log").find("bound rule PAPER_K3"), std::string::npos);
  EXPECT_NE(Slurp(out + "/logs/learned_calibrated-1/disturbance_predictor.log").find("bound rule CALIBRATED"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(out) / "recordings/learned_calibrated-1.skyrec"));
  // Both modes in the comparison against the baselines (none flown here: null) and on the page.
  EXPECT_TRUE(summary["comparison"]["over_restrictive"].contains("learned_calibrated"));
  EXPECT_TRUE(summary["comparison"]["over_restrictive"]["learned_calibrated"].is_null());
  EXPECT_NE(Slurp(out + "/index.html").find("learned, calibrated"), std::string::npos);
}

TEST_F(ExperimentCommandTest, TheFixedBoxModeFliesEndToEndAndReportsItsVerdictValidity) {
  // The small canyon's calibrated fixed_box, the fixed-box mode only: every bounds sample the verifier used is
  // the fixed box, and the summary has the mode with its verdict validity.
  const std::string text = SmallCanyonWithModes("modes: [SHIELD_MODE_FIXED_BOX]");
  ASSERT_NE(text.find("fixed_box {"), std::string::npos);
  const std::string scenario = (root_ / "fixed_box.textproto").string();
  std::ofstream(scenario) << text;
  const std::string out = (root_ / "fixed_box").string();
  const int code = RunSkyshield("experiment --scenario " + scenario + " --flights 1 --seed 3 --no-progress --domain " +
                                    std::to_string(lease_.id()) + " --out " + out,
                                out + ".log");
  ASSERT_EQ(code, 0) << Slurp(out + ".log");
  const nlohmann::json summary = testing::CheckRunDirectory(out);
  ASSERT_TRUE(summary["modes"].contains("fixed_box"));
  EXPECT_FALSE(summary["modes"].contains("learned"));
  const nlohmann::json& m = summary["modes"]["fixed_box"];
  EXPECT_EQ(m["flights"], 1);
  EXPECT_TRUE(m["bound_rule"].is_null());
  // A box calibrated to 99 % validity may prove nothing on this short flight (measured: no safe verdict); then
  // the validity is undefined and, every action replaced, the policy never trains.
  const int64_t safe_verdicts = m["verdict_validity_detail"]["whole_flight"]["safe_verdicts"].get<int64_t>();
  if (safe_verdicts == 0) {
    EXPECT_TRUE(m["verdict_validity"].is_null()) << m.dump();
    EXPECT_EQ(m["training_steps"].get<int>(), 0);
  } else {
    ASSERT_TRUE(m["verdict_validity"].is_number()) << m.dump();
    EXPECT_GE(m["verdict_validity"].get<double>(), 0.0);
    EXPECT_LE(m["verdict_validity"].get<double>(), 1.0);
    EXPECT_GT(m["training_steps"].get<int>(), 0);
  }
  // The fixed box is what the verifier used: its coverage of the measured w is the calibrated box's.
  EXPECT_GT(m["coverage"].get<double>(), 0.9);
  EXPECT_NE(Slurp(out + "/index.html").find("fixed box (scenario fixed_box)"), std::string::npos);
}

TEST_F(ExperimentCommandTest, AFixedBoxFlightWithoutAFixedBoxIsExitTwoNamingTheField) {
  const std::string log = (root_ / "no_box.log").string();
  std::string text = Slurp(kSmallCanyon);
  const size_t at = text.find("fixed_box {");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find("\n}\n", at) + 3 - at);
  const std::string scenario = (root_ / "no_box.textproto").string();
  std::ofstream(scenario) << text;
  EXPECT_EQ(RunSkyshield("fly --stack dds --mode fixed_box --scenario " + scenario + " --domain " + std::to_string(lease_.id()), log), 2);
  EXPECT_NE(Slurp(log).find("fixed_box"), std::string::npos) << Slurp(log);
}

TEST_F(ExperimentCommandTest, ADomainWhereAnotherStackFliesIsRefused) {
  // A real-time flight of the small canyon (about 25 s) on the same domain, in the background.
  const std::string up_log = (root_ / "up.log").string();
  ASSERT_EQ(std::system((kSkyshield + " up --real-time --scenario " + kSmallCanyon + " --domain " + std::to_string(lease_.id()) +
                         " --log-dir " + (root_ / "up-logs").string() + " >" + up_log + " 2>&1 & echo $! >" +
                         (root_ / "up.pid").string())
                            .c_str()),
            0);
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the stack is up and the gateway publishing
  int code = -1;
  const std::string out = Experiment("foreign", &code);
  EXPECT_EQ(code, 2) << Slurp(out + ".log");
  EXPECT_NE(Slurp(out + ".log").find("another stack"), std::string::npos) << Slurp(out + ".log");
  EXPECT_FALSE(fs::exists(fs::path(out) / "manifest.json"));
  // SIGTERM: the gateway lands first (up to 30 s of simulated descent). Wait for the whole stack to be gone, so
  // that it is off the domain before the lease is released for the next test.
  std::system(("pid=$(cat " + (root_ / "up.pid").string() +
               "); kill $pid 2>/dev/null; for i in $(seq 600); do case \"$(ps -o stat= -p $pid)\" in ''|Z*) break;; esac; "
               "sleep 0.1; done")
                  .c_str());
}

TEST_F(ExperimentCommandTest, BadInputIsExitTwoWithAClearMessage) {
  const std::string log = (root_ / "bad.log").string();
  EXPECT_EQ(RunSkyshield("experiment --scenario " + kSmallCanyon + " --flights 0", log), 2);
  EXPECT_EQ(RunSkyshield("experiment --scenario /no/such/scenario.textproto", log), 2);
  EXPECT_NE(Slurp(log).find("scenario"), std::string::npos) << Slurp(log);
  const std::string broken = (root_ / "broken.textproto").string();
  std::ofstream(broken) << Slurp(kSmallCanyon) << "\nshield { horizon_steps: -3 }\n";
  EXPECT_EQ(RunSkyshield("experiment --scenario " + broken + " --out " + (root_ / "never").string(), log), 2);
  EXPECT_FALSE(fs::exists(root_ / "never" / "manifest.json"));
  // An output directory that already holds a run is never overwritten.
  fs::create_directories(root_ / "taken");
  std::ofstream(root_ / "taken" / "manifest.json") << "{}";
  EXPECT_EQ(RunSkyshield("experiment --scenario " + kSmallCanyon + " --out " + (root_ / "taken").string(), log), 2);
  EXPECT_NE(Slurp(log).find("already holds a run"), std::string::npos) << Slurp(log);
  EXPECT_EQ(Slurp((root_ / "taken" / "manifest.json").string()), "{}");
  EXPECT_EQ(RunSkyshield("report " + (root_ / "taken").string(), log), 2);
  EXPECT_EQ(RunSkyshield("report " + (root_ / "no-such-dir").string(), log), 2);
}

}  // namespace
}  // namespace skyshield::cli
