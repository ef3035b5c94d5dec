#include "skyshield/identify_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "skyshield/exit_codes.h"
#include "skyshield/fly_command.h"
#include "util/input_error.h"

namespace skyshield::cli {
namespace {

constexpr double kPeriodS = 0.02;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/identify_command_test_" + name; }

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result RunIdentify(const IdentifyCommandOptions& options) {
  std::ostringstream out, err;
  const int code = RunIdentifyCommand(options, out, err);
  return {code, out.str(), err.str()};
}

// A trace with the columns identify reads: an exact lag with τ = tau_s on both axes, the first `grounded` rows on
// the ground (their attitude not following the lag).
std::string LagTrace(double tau_s, int rows, int grounded) {
  const double a = std::exp(-kPeriodS / tau_s);
  std::ostringstream csv;
  csv.precision(17);
  csv << "time_s,step,roll_rad,pitch_rad,ground_contact,meas_roll_rad,meas_pitch_rad,true_roll_rad,true_pitch_rad\n";
  double roll = 0.0, pitch = 0.0;
  for (int k = 0; k < rows; ++k) {
    const double roll_c = 0.1 * std::sin(0.3 * k), pitch_c = 0.05 * std::cos(0.17 * k);
    const bool ground = k < grounded;
    csv << k * kPeriodS << ',' << k << ',' << roll_c << ',' << pitch_c << ',' << (ground ? 1 : 0) << ',' << roll << ','
        << pitch << ',' << 2 * roll << ',' << 2 * pitch << '\n';
    roll = ground ? 0.3 : a * roll + (1 - a) * roll_c;
    pitch = ground ? -0.2 : a * pitch + (1 - a) * pitch_c;
  }
  return csv.str();
}

TEST(AttitudeLagDataFromTraceTest, ReadsAirborneTransitionsOfAnExactLag) {
  std::istringstream in(LagTrace(0.06, 200, 5));
  const AttitudeLagData data = AttitudeLagDataFromTrace(in, "t.csv", false);
  EXPECT_EQ(data.steps, 200);
  EXPECT_EQ(data.roll.size(), 194u);  // 5 grounded rows and the last one give no transition
  EXPECT_EQ(data.skipped_steps, 6);
  EXPECT_NEAR(data.period_s, kPeriodS, 1e-12);
  const dynamics::AttitudeLagIdentification id = dynamics::IdentifyAttitudeLag(data.roll, data.pitch, data.period_s);
  EXPECT_NEAR(id.pooled.tau_s, 0.06, 1e-9);
}

TEST(AttitudeLagDataFromTraceTest, TruthReadsTheTrueColumns) {
  std::istringstream estimate_in(LagTrace(0.06, 50, 0)), truth_in(LagTrace(0.06, 50, 0));
  const AttitudeLagData estimate = AttitudeLagDataFromTrace(estimate_in, "t.csv", false);
  const AttitudeLagData truth = AttitudeLagDataFromTrace(truth_in, "t.csv", true);
  ASSERT_EQ(truth.roll.size(), 49u);
  EXPECT_DOUBLE_EQ(truth.roll[10].attitude_rad, 2 * estimate.roll[10].attitude_rad);
  EXPECT_DOUBLE_EQ(truth.pitch[10].next_attitude_rad, 2 * estimate.pitch[10].next_attitude_rad);
}

TEST(AttitudeLagDataFromTraceTest, SkipsGapsInTheSteps) {
  std::string csv = LagTrace(0.06, 40, 0);
  // Drop the row of step 20: steps 19 and 21 are no transition.
  std::istringstream probe(csv);
  std::ostringstream without;
  std::string line;
  for (int i = 0; std::getline(probe, line); ++i) {
    if (i != 21) without << line << '\n';  // line 0 is the header
  }
  std::istringstream in(without.str());
  const AttitudeLagData data = AttitudeLagDataFromTrace(in, "t.csv", false);
  EXPECT_EQ(data.steps, 39);
  EXPECT_EQ(data.roll.size(), 37u);
}

TEST(AttitudeLagDataFromTraceTest, RejectsMissingColumnsBadCellsAndAVaryingTimeStep) {
  std::istringstream old_trace("time_s,step,roll_rad,pitch_rad,ground_contact\n0,0,0,0,0\n");
  try {
    AttitudeLagDataFromTrace(old_trace, "old.csv", false);
    FAIL() << "expected util::InputError";
  } catch (const util::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("meas_roll_rad"), std::string::npos) << e.what();
  }
  std::string csv = LagTrace(0.06, 20, 0);
  std::string bad = csv;
  bad.replace(bad.rfind("\n", bad.size() - 2) + 1, 1, "x");
  std::istringstream bad_in(bad);
  EXPECT_THROW(AttitudeLagDataFromTrace(bad_in, "bad.csv", false), util::InputError);
  std::istringstream empty("");
  EXPECT_THROW(AttitudeLagDataFromTrace(empty, "empty.csv", false), util::InputError);
  // Step 10 at t = 0.5 s: the time step changes from 0.02 s.
  std::ostringstream varying;
  varying << "time_s,step,roll_rad,pitch_rad,ground_contact,meas_roll_rad,meas_pitch_rad\n";
  for (int k = 0; k < 20; ++k) varying << (k < 10 ? k * 0.02 : 0.5 + k * 0.02) << ',' << k << ",0.1,0.1,0,0,0\n";
  std::istringstream varying_in(varying.str());
  EXPECT_THROW(AttitudeLagDataFromTrace(varying_in, "varying.csv", false), util::InputError);
}

loop::StateSample State(uint64_t seq, double z_m, double roll, double pitch, double roll_c, double pitch_c) {
  loop::StateSample s;
  s.seq = seq;
  s.x(2) = z_m;
  s.attitude_rad << roll, pitch, 0.0;
  s.applied << 0.3, roll_c, pitch_c;
  s.applied_source = seq == 0 ? loop::CommandSource::kNone : loop::CommandSource::kPolicy;
  return s;
}

TEST(AttitudeLagDataFromStatesTest, PairsEachStateWithTheInputAppliedIntoIt) {
  const double tau_s = 0.07, a = std::exp(-kPeriodS / tau_s);
  std::vector<loop::StateSample> states;
  double roll = 0.0, pitch = 0.0;
  for (uint64_t seq = 0; seq < 120; ++seq) {
    const double roll_c = 0.1 * std::sin(0.2 * seq), pitch_c = -0.08 * std::cos(0.3 * seq);
    // θ_seq = a θ_{seq−1} + (1 − a) θ_c, with θ_c the input applied from seq − 1 to seq (carried by state seq).
    if (seq > 0) {
      roll = a * roll + (1 - a) * roll_c;
      pitch = a * pitch + (1 - a) * pitch_c;
    }
    // On the ground for 10 steps (z 0.0), then up; the attitude before take-off does not follow the lag.
    const double z = seq < 10 ? 0.0 : 0.3;
    states.push_back(State(seq, z, seq < 10 ? 0.5 : roll, seq < 10 ? 0.5 : pitch, roll_c, pitch_c));
  }
  std::swap(states[30], states[31]);  // receive order is not seq order
  const AttitudeLagData data = AttitudeLagDataFromStates(states, kPeriodS);
  EXPECT_EQ(data.roll.size(), 109u);  // states 10 … 119, each but the first with its predecessor
  const dynamics::AttitudeLagIdentification id = dynamics::IdentifyAttitudeLag(data.roll, data.pitch, data.period_s);
  EXPECT_NEAR(id.roll.tau_s, tau_s, 1e-9);
  EXPECT_NEAR(id.pitch.tau_s, tau_s, 1e-9);
}

TEST(AttitudeLagDataFromStatesTest, NeverAirborneGivesNoTransition) {
  std::vector<loop::StateSample> states;
  for (uint64_t seq = 0; seq < 50; ++seq) states.push_back(State(seq, 0.005, 0.0, 0.0, 0.1, 0.1));
  EXPECT_TRUE(AttitudeLagDataFromStates(states, kPeriodS).roll.empty());
  EXPECT_TRUE(AttitudeLagDataFromStates({}, kPeriodS).roll.empty());
}

TEST(IdentifyCommandTest, BadInputExitsTwoNamingTheFile) {
  IdentifyCommandOptions none;
  EXPECT_EQ(RunIdentify(none).code, kExitBadInput);
  IdentifyCommandOptions missing;
  missing.trace_path = TempPath("no_such.csv");
  Result r = RunIdentify(missing);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(missing.trace_path), std::string::npos) << r.err;
  IdentifyCommandOptions no_recording;
  no_recording.recording_path = TempPath("no_such.rec");
  r = RunIdentify(no_recording);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(no_recording.recording_path), std::string::npos) << r.err;
  IdentifyCommandOptions truth_of_recording = no_recording;
  truth_of_recording.truth = true;
  EXPECT_EQ(RunIdentify(truth_of_recording).code, kExitBadInput);
  // Too few airborne steps.
  IdentifyCommandOptions short_trace;
  short_trace.trace_path = TempPath("short.csv");
  std::ofstream(short_trace.trace_path) << LagTrace(0.05, 8, 0);
  r = RunIdentify(short_trace);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(short_trace.trace_path), std::string::npos) << r.err;
}

TEST(IdentifyCommandTest, NoLagOfThatFormExitsOne) {
  // The attitude never moves whatever the command: a = 1.
  IdentifyCommandOptions o;
  o.trace_path = TempPath("frozen.csv");
  std::ofstream csv(o.trace_path);
  csv << "time_s,step,roll_rad,pitch_rad,ground_contact,meas_roll_rad,meas_pitch_rad\n";
  for (int k = 0; k < 40; ++k) csv << k * kPeriodS << ',' << k << ',' << 0.1 * std::sin(k) << ",0.05,0,0.02,0.01\n";
  csv.close();
  const Result r = RunIdentify(o);
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("outside (0, 1)"), std::string::npos) << r.err;
}

// End to end: fly the small canyon with a trace, identify τ from it (the estimate's attitude) and from its truth.
TEST(IdentifyCommandTest, IdentifiesTheSimulatorsTauFromAFlyTrace) {
  FlyCommandOptions fly;
  fly.scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
  fly.trace_path = TempPath("canyon_small.csv");
  std::ostringstream fly_out, fly_err;
  ASSERT_EQ(RunFlyCommand(fly, fly_out, fly_err), kExitOk) << fly_err.str();

  IdentifyCommandOptions o;
  o.trace_path = fly.trace_path;
  o.json = true;
  const Result r = RunIdentify(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* axis : {"roll", "pitch", "pooled"}) {
    EXPECT_NEAR(j[axis]["tau_s"].get<double>(), 0.05, 0.005) << axis;
    EXPECT_GT(j[axis]["samples"].get<int>(), 500) << axis;
    const double a = j[axis]["a"].get<double>();
    EXPECT_NEAR(j[axis]["free_fit"]["b"].get<double>(), 1.0 - a, 0.01) << axis;
  }
  EXPECT_EQ(j["kind"], "trace");
  EXPECT_EQ(j["attitude"], "estimate");

  o.truth = true;
  const Result truth = RunIdentify(o);
  ASSERT_EQ(truth.code, kExitOk) << truth.err;
  EXPECT_NEAR(nlohmann::json::parse(truth.out)["pooled"]["tau_s"].get<double>(), 0.05, 1e-6);

  o.json = false;
  o.truth = false;
  const Result text = RunIdentify(o);
  ASSERT_EQ(text.code, kExitOk);
  EXPECT_NE(text.out.find("pooled"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace skyshield::cli
