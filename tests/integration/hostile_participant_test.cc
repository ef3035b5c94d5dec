// A participant on the stack's domain that knows the drone id sends well-formed but hostile samples (README
// "Security and faults"): a state with seq 2⁶³, a state whose time goes back, a `world` without walls, zero-width
// bounds, a goal behind a wall and a plan_complete goal. Before the services defended against them, the seq
// latched every service's gate (the verifier answered nothing more, the drone flew its fail-safe), the time
// going back crashed the mission, the forged plan_complete ended the flight at once, and a plausible forged state
// stream (seqs two apart, times consistent) took every service's sequence gate over. Now the flight goes on,
// shielded, and every service counts what it refused.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "domain_lease.h"
#include "loop_observer.h"
#include "skyshield/local_stack.h"

namespace skyshield::testing {
namespace {

using namespace std::chrono_literals;

TEST(HostileParticipant, WellFormedHostileSamplesNeitherStopNorSteerTheFlight) {
  DomainLease domain;
  LoopObserver observer(domain.id(), dds::QosFilePath(dds::QosFile::kDefault));
  std::mutex goals_mutex;
  std::vector<loop::GoalSample> goals;
  dds::Participant watcher(dds::Participant::Options{domain.id(), dds::QosFilePath(dds::QosFile::kDefault), "test.goals", {}, {}});
  dds::TypedReader<msg::GoalPubSubType> goal_reader(watcher, dds::kGoalTopic, [&](msg::Goal&& m) {
    std::lock_guard<std::mutex> lock(goals_mutex);
    goals.push_back(dds::Decode(m));
  });
  cli::LocalStackOptions options;
  options.scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
  options.domain_id = domain.id();
  options.bin_dir = SKYSHIELD_SERVICES_DIR;
  options.log_dir = ::testing::TempDir() + "/skyshield-hostile-" + std::to_string(domain.id());
  options.extra_args["drone_gateway"] = {"--wait-readers", "5"};  // the four services and the observer
  options.lockstep = false;  // 50 Hz: the flight lasts long enough for the attack to land mid-flight
  cli::LocalStack stack(options);
  stack.Start();
  ASSERT_TRUE(observer.WaitFor([&] { return !observer.state_samples.empty() && observer.state_samples.back().seq >= 100; }, 60s));

  dds::Participant rogue(dds::Participant::Options{domain.id(), dds::QosFilePath(dds::QosFile::kDefault), "rogue.hostile", {}, {}});
  dds::TypedWriter<msg::StatePubSubType> state_writer(rogue, dds::kStateTopic);
  dds::TypedWriter<msg::GoalPubSubType> goal_writer(rogue, dds::kGoalTopic);
  dds::TypedWriter<msg::DisturbanceBoundsPubSubType> bounds_writer(rogue, dds::kBoundsTopic);
  dds::TypedWriter<msg::WorldPubSubType> world_writer(rogue, dds::kWorldTopic);
  std::this_thread::sleep_for(1s);  // discovery

  const uint64_t attack_seq = observer.LastStateSeq();
  const loop::StateSample latest = observer.Snapshot(observer.state_samples).back();
  // No walls.
  loop::WorldSample empty;
  empty.drone_id = "cf1";
  empty.scenario_name = "canyon_small";
  world_writer.Write(dds::Encode(empty));
  for (int round = 0; round < 10; ++round) {
    const uint64_t now_seq = observer.LastStateSeq();
    // Zero-width bounds for the coming steps.
    for (uint64_t k = now_seq; k < now_seq + 5; ++k) {
      loop::BoundsSample zero;
      zero.drone_id = "cf1";
      zero.state_seq = k;
      zero.kind = loop::BoundsKind::kLearned;
      bounds_writer.Write(dds::Encode(zero));
      // Paced: the topic is KEEP_LAST 1 on both sides, so a burst may be overwritten before it is sent.
      std::this_thread::sleep_for(2ms);
    }
    // A goal far behind the canyon's wall, and the end of the plan.
    loop::GoalSample behind;
    behind.drone_id = "cf1";
    behind.seq = now_seq + 1;
    behind.goal << 5.0, latest.x(1), 0.5, 0.0, 0.0, 0.0;
    behind.plan_index = 1;
    goal_writer.Write(dds::Encode(behind));
    loop::GoalSample done = behind;
    done.goal = latest.x;
    done.plan_complete = true;
    goal_writer.Write(dds::Encode(done));
    std::this_thread::sleep_for(50ms);
  }

  // The seq of 2⁶³: valid in every other respect.
  loop::StateSample huge = latest;
  huge.seq = uint64_t{1} << 63;
  huge.sim_time_s = 1e6;
  state_writer.Write(dds::Encode(huge));
  // The next step's state, with a time from before the flight began.
  loop::StateSample back = latest;
  back.seq = attack_seq + 1;
  back.sim_time_s = 0.0;
  state_writer.Write(dds::Encode(back));
  // The flight goes on: states 150 steps after the attack, the gateway still flying, commands from the verifier
  // for them (its gate is not latched), goals from the mission for them (nor is its).
  // A plausible forged stream: seqs two apart from the real step, times consistent (before the one-writer rule,
  // every sequence gate followed it and refused the gateway's own states).
  for (int i = 0; i < 100; ++i) {
    loop::StateSample forged = latest;
    forged.seq = attack_seq + 2 * static_cast<uint64_t>(i + 1);
    forged.sim_time_s = latest.sim_time_s + 0.04 * (i + 1);
    state_writer.Write(dds::Encode(forged));
    std::this_thread::sleep_for(5ms);
  }
  // The observer sees the rogue's states too; the real stream is the one `truth` (the gateway's alone) follows.
  const auto real_last = [&] {
    uint64_t last = 0;
    for (const auto& t : observer.truth_samples) last = std::max(last, t.state_seq);
    return last;
  };
  ASSERT_TRUE(observer.WaitFor([&] { return real_last() >= attack_seq + 150; }, 30s))
      << "the flight stopped (attack at " << attack_seq << ")";
  EXPECT_TRUE(stack.supervisor().running("drone_gateway")) << "the forged plan_complete ended the flight";
  for (const std::string service : {"safety_verifier", "policy", "disturbance_predictor", "mission"}) {
    EXPECT_TRUE(stack.supervisor().running(service)) << service << " died";
  }
  uint64_t verifier_commands_after = 0;
  for (const auto& c : observer.Snapshot(observer.command_samples)) {
    if (c.state_seq > attack_seq + 100) ++verifier_commands_after;
  }
  EXPECT_GT(verifier_commands_after, 40u);
  // The gateway's states only: the gateway stamps truth(k) with state(k)'s stamp; the rogue's copies carry old ones.
  std::map<uint64_t, int64_t> real_stamp;
  for (const auto& t : observer.Snapshot(observer.truth_samples)) real_stamp[t.state_seq] = t.stamp_ns;
  uint64_t shielded_after = 0, failsafe_after = 0;
  for (const auto& s : observer.Snapshot(observer.state_samples)) {
    const auto real = real_stamp.find(s.seq);
    if (s.seq <= attack_seq + 100 || real == real_stamp.end() || real->second != s.stamp_ns) continue;
    (s.applied_source == loop::CommandSource::kFailsafe ? failsafe_after : shielded_after) += 1;
  }
  EXPECT_GT(shielded_after, 40u);
  EXPECT_LT(failsafe_after, shielded_after / 10 + 1);
  {
    std::lock_guard<std::mutex> lock(goals_mutex);
    uint64_t mission_goals_after = 0;
    for (const auto& g : goals) {
      if (g.seq > attack_seq + 100 && !g.plan_complete && g.goal(0) < 4.0) ++mission_goals_after;
    }
    EXPECT_GT(mission_goals_after, 40u);
  }
  std::this_thread::sleep_for(2500ms);  // two health periods
  const auto health = observer.Health();
  for (const std::string service : {"drone_gateway", "safety_verifier", "policy", "disturbance_predictor", "mission"}) {
    ASSERT_EQ(health.count(service), 1u) << service;
    std::cout << service << ": " << health.at(service).rejected_samples << " rejected; " << health.at(service).detail << '\n';
  }
  for (const std::string service : {"safety_verifier", "policy", "disturbance_predictor", "mission"}) {
    EXPECT_GT(health.at(service).rejected_samples, 0u) << service << " refused nothing: " << health.at(service).detail;
  }
  EXPECT_GT(health.at("drone_gateway").rejected_samples, 0u) << "the forged goals were not refused";
  for (const std::string service : {"safety_verifier", "policy", "disturbance_predictor", "mission"}) {
    const std::string& detail = health.at(service).detail;
    const size_t at = detail.find("foreign_states=");
    ASSERT_NE(at, std::string::npos) << service << ": " << detail;
    EXPECT_GE(std::stoul(detail.substr(at + 15)), 100u) << service << ": the rogue's states were not refused as another writer's";
  }
  {
    // The predictor writes the bounds: the rogue's zero-width ones are another writer's, refused at the verifier.
    // Not every one the rogue writes reaches the verifier's handler: the topic is KEEP_LAST 1 and, on one host,
    // data-shared, so a sample the reader has not yet taken is overwritten by the next (a full ctest run on two
    // cores once delivered 11 of 50 paced 2 ms apart, alone 50 of 50). So the rogue goes on writing, paced, for
    // the steps to come, until the verifier's health has counted 25 refused (at most 20 s of the ~30 s flight);
    // without the one-writer rule the count stays 0.
    const auto foreign_bounds = [&]() -> uint64_t {
      const auto now = observer.Health();
      if (now.count("safety_verifier") == 0) return 0;
      const std::string& detail = now.at("safety_verifier").detail;
      const size_t at = detail.find("foreign_bounds=");
      return at == std::string::npos ? 0 : std::stoull(detail.substr(at + 15));
    };
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    uint64_t written = 0;
    while (foreign_bounds() < 25 && std::chrono::steady_clock::now() < deadline) {
      loop::BoundsSample zero;
      zero.drone_id = "cf1";
      zero.state_seq = observer.LastStateSeq() + 1;
      zero.kind = loop::BoundsKind::kLearned;
      bounds_writer.Write(dds::Encode(zero));
      ++written;
      std::this_thread::sleep_for(10ms);
    }
    const auto after = observer.Health();
    const std::string detail = after.count("safety_verifier") != 0 ? after.at("safety_verifier").detail : "";
    EXPECT_GE(foreign_bounds(), 25u) << "the rogue's bounds were not refused as another writer's (" << written
                                     << " more written): " << detail;
    std::cout << "the verifier refused " << foreign_bounds() << " of the rogue's bounds (50 + " << written << " written)\n";
    EXPECT_TRUE(stack.supervisor().running("drone_gateway")) << "the flight ended while the rogue wrote bounds";
  }
  for (const auto& truth : observer.Snapshot(observer.truth_samples)) ASSERT_FALSE(truth.collided);
  stack.Stop();
}

}  // namespace
}  // namespace skyshield::testing
