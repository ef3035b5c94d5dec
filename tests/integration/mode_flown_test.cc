// The mode flown is the mode reported: `skyshield fly --stack dds --mode M` against a scenario file that says
// the other mode flies M in every service (the predictor's bounds show it), and the summary and the
// recording's header say M. Without --mode, the scenario's mode is flown and reported. Real processes, real
// DDS on loopback, one domain per flight (DomainLease).
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "domain_lease.h"
#include "recording/recording_format.h"
#include "recording/recording_reader.h"

namespace skyshield::testing {
namespace {

const std::string kSmallCanyon = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
const std::string kSkyshield = std::string(SKYSHIELD_SERVICES_DIR) + "/skyshield/skyshield";

/// The small canyon with its `mode:` line replaced.
std::string ScenarioSaying(const std::string& mode_enum, const std::string& name) {
  std::ifstream in(kSmallCanyon);
  std::stringstream text;
  text << in.rdbuf();
  const std::string replaced =
      std::regex_replace(text.str(), std::regex("\\nmode: SHIELD_MODE_[A-Z]+"), "\nmode: " + mode_enum);
  EXPECT_NE(text.str().find("\nmode: SHIELD_MODE_"), std::string::npos) << "the small canyon has no mode line";
  const std::string path = ::testing::TempDir() + "/mode_flown_" + name + ".textproto";
  std::ofstream(path) << replaced;
  return path;
}

struct FlownFlight {
  nlohmann::json summary;
  std::string header_mode;
};

FlownFlight Fly(const std::string& scenario, const std::string& mode_option, const std::string& name) {
  DomainLease domain;
  const std::string recording = ::testing::TempDir() + "/mode_flown_" + name + ".skyrec";
  std::remove(recording.c_str());
  std::string command = kSkyshield + " fly --stack dds --scenario " + scenario + " --domain " +
                        std::to_string(domain.id()) + " --seed 3 --record " + recording;
  if (!mode_option.empty()) command += " --mode " + mode_option;
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (pipe != nullptr && fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  EXPECT_EQ(status, 0) << command << "\n" << out;
  FlownFlight flight;
  flight.summary = nlohmann::json::parse(out, nullptr, false);
  EXPECT_FALSE(flight.summary.is_discarded()) << out;
  recording::RecordingReader reader(recording);
  flight.header_mode = recording::ShieldModeName(reader.header().mode());
  return flight;
}

TEST(ModeFlown, LearnedFlownAgainstAScenarioThatSaysRestrictive) {
  const FlownFlight f = Fly(ScenarioSaying("SHIELD_MODE_RESTRICTIVE", "says_restrictive"), "learned", "learned");
  EXPECT_EQ(f.summary.value("mode", ""), "learned");
  EXPECT_EQ(f.header_mode, "learned");
  // The predictor really learned: some commands were decided with learned bounds.
  EXPECT_GT(f.summary.value("learned_bounds_steps", 0), 0) << f.summary.dump();
}

TEST(ModeFlown, RestrictiveFlownAgainstAScenarioThatSaysLearned) {
  const FlownFlight f = Fly(ScenarioSaying("SHIELD_MODE_LEARNED", "says_learned"), "restrictive", "restrictive");
  EXPECT_EQ(f.summary.value("mode", ""), "restrictive");
  EXPECT_EQ(f.header_mode, "restrictive");
  EXPECT_EQ(f.summary.value("learned_bounds_steps", -1), 0) << f.summary.dump();
  EXPECT_GT(f.summary.value("commands", 0), 0);
}

TEST(ModeFlown, WithoutModeTheScenariosModeIsFlownAndReported) {
  const FlownFlight f = Fly(ScenarioSaying("SHIELD_MODE_RESTRICTIVE", "default_restrictive"), "", "default");
  EXPECT_EQ(f.summary.value("mode", ""), "restrictive");
  EXPECT_EQ(f.header_mode, "restrictive");
  EXPECT_EQ(f.summary.value("learned_bounds_steps", -1), 0) << f.summary.dump();
  // The keys README "skyshield fly" lists for --stack dds, no more, no fewer.
  const std::set<std::string> documented = {
      "scenario", "stack", "backend", "mode", "timing", "seed", "steps", "completed", "collided", "min_clearance_m", "duration_s",
      "tracking_error_m", "commands", "safe", "replaced", "safe_share", "failsafe_steps", "learned_bounds_steps",
      "verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p50", "loop_latency_ms_p99",
      "gateway_round_trip_ms_p50", "gateway_round_trip_ms_p99", "services_ok", "interrupted", "gateway_end", "gateway_exit_status",
      "wall_time_s", "steps_per_s", "recording", "rejected_samples", "undecodable_samples", "log_dir"};
  std::set<std::string> keys;
  for (const auto& item : f.summary.items()) keys.insert(item.key());
  EXPECT_EQ(keys, documented);
}

}  // namespace
}  // namespace skyshield::testing
