// The distributed system end to end: real service processes, real DDS on loopback, a unique domain per test
// (DomainLease). Flies deploy/scenarios/canyon_small.textproto in lockstep.
#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dds/qos_profiles.h"
#include "domain_lease.h"
#include "skyshield/local_stack.h"
#include "loop_observer.h"
#include "rogue_publisher.h"

namespace skyshield::testing {
namespace {

using namespace std::chrono_literals;

const std::string kScenario = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";

cli::LocalStackOptions StackOptions(int domain, const std::string& test_name) {
  cli::LocalStackOptions options;
  options.scenario_path = kScenario;
  options.domain_id = domain;
  options.bin_dir = SKYSHIELD_SERVICES_DIR;
  options.log_dir = ::testing::TempDir() + "/skyshield-" + test_name + "-" + std::to_string(domain);
  options.seed = 7;
  return options;
}

struct FlightRecord {
  std::vector<loop::CommandSample> commands;
  std::vector<loop::StateSample> states;
  std::vector<loop::TruthSample> truths;
  uint64_t lost_commands = 0;  // what DDS told the observer it lost
  uint64_t lost_truths = 0;
  bool finished = false;
};

FlightRecord FlyOnce(const std::string& test_name) {
  DomainLease domain;
  LoopObserver observer(domain.id(), dds::QosFilePath(dds::QosFile::kDefault));
  cli::LocalStackOptions options = StackOptions(domain.id(), test_name);
  // state(0) waits for the four services and for this observer's readers to match their writers (else, on a
  // loaded machine, it could miss the first steps' commands), then 200 ms more for the writers' side of the
  // match, as LocalStack does for a recorder.
  observer.AnnounceReadyWhenMatched(options.drone_id);
  options.extra_args["drone_gateway"] = {"--wait-readers", "5", "--wait-for",
                                         "mission,disturbance_predictor,policy,safety_verifier,test_observer",
                                         "--startup-settle-ms", "200"};
  cli::LocalStack stack(options);
  stack.Start();
  const auto exits = stack.WaitForFlight(120s);
  FlightRecord record;
  record.finished = !exits.empty() && exits.front().name == "drone_gateway" && exits.front().status == 0;
  stack.Stop();
  std::this_thread::sleep_for(200ms);
  record.commands = observer.Snapshot(observer.command_samples);
  record.states = observer.Snapshot(observer.state_samples);
  record.truths = observer.Snapshot(observer.truth_samples);
  record.lost_commands = observer.LostCommands();
  record.lost_truths = observer.LostTruths();
  return record;
}

TEST(ClosedLoop, LockstepFlightIsReproducibleForTheSameSeed) {
  const FlightRecord first = FlyOnce("repro_a");
  const FlightRecord second = FlyOnce("repro_b");
  ASSERT_TRUE(first.finished);
  ASSERT_TRUE(second.finished);
  ASSERT_GT(first.commands.size(), 500u);
  // The flight ends at the same step in both runs.
  ASSERT_FALSE(first.states.empty());
  ASSERT_FALSE(second.states.empty());
  ASSERT_EQ(first.states.back().seq, second.states.back().seq);
  // Compared by step: everything both runs show must be identical. The observer is a subscriber like any other
  // on KEEP_LAST 1 topics: when its thread is held up (a loaded machine) a sample superseded before it was taken
  // is gone for it, and DDS says so (SAMPLE_LOST): an artefact of observing, not of the flight (measured: a
  // callback held 30 ms every 50 samples saw 290-593 of 1256 commands, with shared memory or UDP alike, and every
  // missing one was counted lost), and the answer to the very last state may come after the stack was stopped. It announces itself ready before state(0), so it does see the start.
  std::map<uint64_t, loop::CommandSample> by_seq;
  for (const auto& c : second.commands) by_seq[c.state_seq] = c;
  size_t compared = 0, policy_steps = 0;
  for (const auto& a : first.commands) {
    const auto it = by_seq.find(a.state_seq);
    if (it == by_seq.end()) continue;
    const auto& b = it->second;
    ++compared;
    // Stop at the first divergence: everything after it differs too.
    ASSERT_EQ(a.source, b.source) << "step " << a.state_seq << " reasons " << a.reason << " / " << b.reason;
    ASSERT_EQ(a.safe, b.safe) << "step " << a.state_seq;
    ASSERT_EQ(a.reason, b.reason) << "step " << a.state_seq;
    ASSERT_EQ(a.u, b.u) << "step " << a.state_seq << " reason " << a.reason;  // bit for bit
    ASSERT_EQ(a.bounds_kind, b.bounds_kind) << "step " << a.state_seq;
    ASSERT_EQ(a.proposal_received, b.proposal_received) << "step " << a.state_seq;
    policy_steps += a.source == loop::CommandSource::kPolicy;
  }
  const size_t steps = static_cast<size_t>(first.states.back().seq + 1);
  std::cout << "compared " << compared << " of " << steps << " steps (observed commands " << first.commands.size() << " / "
            << second.commands.size() << ", lost in DDS " << first.lost_commands << " / " << second.lost_commands << ")\n";
  // Every step not compared is accounted for: DDS reported its command lost to the observer in one of the runs,
  // or it is the last step, whose command may come after the stop. And at least half the flight is compared
  // (on an idle machine: every step), and every true position both runs show, bit for bit: a divergence
  // anywhere moves every position after it.
  EXPECT_LE(steps - compared, first.lost_commands + second.lost_commands + 1);
  EXPECT_GE(2 * compared, steps);
  std::map<uint64_t, loop::TruthSample> truth_by_seq;
  for (const auto& t : second.truths) truth_by_seq[t.state_seq] = t;
  size_t truths_compared = 0;
  for (const auto& truth : first.truths) {
    ASSERT_FALSE(truth.collided) << "step " << truth.state_seq;
    const auto it = truth_by_seq.find(truth.state_seq);
    if (it == truth_by_seq.end()) continue;
    ++truths_compared;
    ASSERT_EQ(truth.true_position_m, it->second.true_position_m) << "step " << truth.state_seq;
  }
  EXPECT_LE(steps - truths_compared, first.lost_truths + second.lost_truths);
  EXPECT_GE(2 * truths_compared, steps);
  // The shield passed some of the policy's actions and replaced others.
  EXPECT_GT(policy_steps, 0u);
  EXPECT_LT(policy_steps, compared);
}

TEST(ClosedLoop, KillingTheVerifierTriggersTheGatewayFailsafeAndARestartResumesShieldedFlight) {
  DomainLease domain;
  LoopObserver observer(domain.id(), dds::QosFilePath(dds::QosFile::kUdpOnly));
  cli::LocalStackOptions options = StackOptions(domain.id(), "kill_verifier");
  // UDP only: with Fast DDS 2.9.1's shared-memory transport a participant restarted after a SIGKILL can reopen
  // the dead one's port and stay deaf (eProsima/Fast-DDS#5053, fixed upstream by #4728; measured here: about
  // one restart in two never received a sample). README "Fast DDS notes" says what this means for deployments.
  options.qos = "udp_only";
  // In lockstep the fail-safe flies every step whose command is later than this (wall clock); generous
  // enough that a loaded machine does not turn shielded steps into fail-safe ones after the restart.
  options.extra_args["drone_gateway"] = {"--wait-readers", "5", "--command-timeout-ms", "150"};
  cli::LocalStack stack(options);
  stack.Start();
  ASSERT_TRUE(observer.WaitFor([&] { return !observer.state_samples.empty() && observer.state_samples.back().seq >= 150; }, 60s));
  ASSERT_TRUE(stack.supervisor().Kill("safety_verifier"));
  const uint64_t last_command = observer.Snapshot(observer.command_samples).back().state_seq;
  ASSERT_TRUE(observer.WaitFor(
      [&] {
        for (const auto& s : observer.state_samples)
          if (s.applied_source == loop::CommandSource::kFailsafe) return true;
        return false;
      },
      30s));
  uint64_t first_failsafe = 0;
  for (const auto& s : observer.Snapshot(observer.state_samples)) {
    if (s.applied_source == loop::CommandSource::kFailsafe) {
      first_failsafe = s.seq;  // state(k+1) reports the input applied during step k
      break;
    }
  }
  // The step after the last command is already flown by the fail-safe: within two control periods.
  EXPECT_LE(first_failsafe, last_command + 2);
  const uint64_t seq_at_restart = observer.LastStateSeq() + 20;
  ASSERT_TRUE(observer.WaitFor([&] { return observer.state_samples.back().seq >= seq_at_restart; }, 30s));
  stack.StartService("safety_verifier");
  ASSERT_TRUE(observer.WaitFor(
      [&] {
        const auto& s = observer.state_samples.back();
        return s.seq > seq_at_restart && s.applied_source != loop::CommandSource::kFailsafe;
      },
      60s))
      << "no shielded command after the restart";
  const auto exits = stack.Stop();
  for (const auto& truth : observer.Snapshot(observer.truth_samples)) ASSERT_FALSE(truth.collided) << truth.state_seq;
}

TEST(ClosedLoop, KillingThePredictorSwitchesTheVerifierToWorstCaseBounds) {
  DomainLease domain;
  LoopObserver observer(domain.id(), dds::QosFilePath(dds::QosFile::kUdpOnly));
  cli::LocalStackOptions options = StackOptions(domain.id(), "kill_predictor");
  // UDP only, as for the killed verifier below: a process killed with SIGKILL leaves its shared-memory ports
  // behind (Fast DDS 2.9.1, README "Fast DDS notes"), and the next stack on this domain id (the next test to
  // lease it) measured deaf with the default profile: its gateway stalled, its recorder stopped at once.
  options.qos = "udp_only";
  options.extra_args["drone_gateway"] = {"--wait-readers", "5"};
  cli::LocalStack stack(options);
  stack.Start();
  ASSERT_TRUE(observer.WaitFor(
      [&] { return !observer.command_samples.empty() && observer.command_samples.back().bounds_kind == loop::BoundsKind::kLearned; },
      60s))
      << "bounds never became learned";
  ASSERT_TRUE(stack.supervisor().Kill("disturbance_predictor"));
  std::this_thread::sleep_for(500ms);  // let the observer receive the last bounds that were in flight
  const uint64_t last_bounds = observer.Snapshot(observer.bounds_samples).back().state_seq;
  ASSERT_TRUE(observer.WaitFor(
      [&] { return !observer.command_samples.empty() && observer.command_samples.back().state_seq > last_bounds + 30; }, 60s));
  const auto commands = observer.Snapshot(observer.command_samples);
  uint64_t first_worst_case = 0;
  for (const auto& c : commands) {
    if (c.state_seq > last_bounds && c.bounds_kind == loop::BoundsKind::kWorstCase) {
      first_worst_case = c.state_seq;
      break;
    }
  }
  ASSERT_GT(first_worst_case, last_bounds);
  // Bounds serve until they are older than the staleness limit (5 steps), then the worst case takes over.
  EXPECT_LE(first_worst_case, last_bounds + 6);
  for (const auto& c : commands) {
    if (c.state_seq >= first_worst_case) {
      EXPECT_EQ(c.bounds_kind, loop::BoundsKind::kWorstCase) << c.state_seq;
    }
  }
  stack.Stop();
}

TEST(ClosedLoop, ARecordingReplaysToTheSameVerdicts) {
  DomainLease domain;
  cli::LocalStackOptions options = StackOptions(domain.id(), "record_replay");
  options.record_path = options.log_dir + "/flight.skyrec";
  options.extra_args["drone_gateway"] = {"--wait-readers", "5"};  // the services and the recorder
  cli::LocalStack stack(options);
  stack.Start();
  const auto exits = stack.WaitForFlight(120s);
  ASSERT_FALSE(exits.empty());
  EXPECT_EQ(exits.back().name, "drone_gateway");  // the recorder may have stopped just before
  stack.Stop();
  // The real `skyshield replay` on the real recording.
  const std::string command = std::string(SKYSHIELD_SERVICES_DIR) + "/skyshield/skyshield replay " + options.record_path;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  const nlohmann::json result = nlohmann::json::parse(out);
  EXPECT_GT(result["compared"].get<int>(), 1000);
  EXPECT_EQ(result["agree"], result["compared"]);
  EXPECT_EQ(result["disagree"], 0);
}

}  // namespace
}  // namespace skyshield::testing
