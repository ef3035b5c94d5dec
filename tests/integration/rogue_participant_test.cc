// A rogue participant on the stack's domain publishes malformed payloads, non-finite values, samples for
// another drone and replays on every topic the services read: everything is rejected and counted (health),
// the loop keeps flying, and no process crashes.
#include <chrono>
#include <iostream>
#include <limits>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <gtest/gtest.h>

#include "dds/qos_profiles.h"
#include "domain_lease.h"
#include "skyshield/local_stack.h"
#include "loop_observer.h"
#include "rogue_publisher.h"

namespace skyshield::testing {
namespace {

using namespace std::chrono_literals;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Publishes garbage under a project type name on one topic.
class RawWriter {
 public:
  RawWriter(dds::Participant& participant, const std::string& topic, const std::string& type_name) : participant_(participant) {
    auto& t = participant.TopicFor(topic, eprosima::fastdds::dds::TypeSupport(new RawPubSubType(type_name)));
    writer_ = participant.publisher().create_datawriter_with_profile(&t, dds::WriterProfile(topic), nullptr,
                                                                     eprosima::fastdds::dds::StatusMask::none());
    if (writer_ == nullptr) throw std::runtime_error("no raw writer on " + topic);
  }
  ~RawWriter() { participant_.publisher().delete_datawriter(writer_); }
  void Write(std::vector<unsigned char> bytes) {
    RawBytes raw{std::move(bytes)};
    writer_->write(&raw);
  }

 private:
  dds::Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

TEST(RogueParticipant, MalformedNonFiniteWrongDroneAndReplayedSamplesAreRejectedAndTheLoopFlies) {
  DomainLease domain;
  LoopObserver observer(domain.id(), dds::QosFilePath(dds::QosFile::kDefault));
  cli::LocalStackOptions options;
  options.scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon_small.textproto";
  options.domain_id = domain.id();
  options.bin_dir = SKYSHIELD_SERVICES_DIR;
  options.log_dir = ::testing::TempDir() + "/skyshield-rogue-" + std::to_string(domain.id());
  options.extra_args["drone_gateway"] = {"--wait-readers", "5"};
  options.lockstep = false;  // 50 Hz real time: the flight lasts long enough for the attack, and real time is exercised
  cli::LocalStack stack(options);
  stack.Start();
  ASSERT_TRUE(observer.WaitFor([&] { return !observer.state_samples.empty() && observer.state_samples.back().seq >= 100; }, 60s));

  // The rogue: a separate participant with typed writers (valid CDR, bad content) and raw writers (bad CDR).
  // Raw garbage needs its own participant, since a participant registers one type per name.
  dds::Participant typed(dds::Participant::Options{domain.id(), dds::QosFilePath(dds::QosFile::kDefault), "rogue.typed", {}, {}});
  dds::Participant raw(dds::Participant::Options{domain.id(), dds::QosFilePath(dds::QosFile::kDefault), "rogue.raw", {}, {}});
  dds::TypedWriter<msg::StatePubSubType> state_writer(typed, dds::kStateTopic);
  dds::TypedWriter<msg::GoalPubSubType> goal_writer(typed, dds::kGoalTopic);
  dds::TypedWriter<msg::ActionProposalPubSubType> proposal_writer(typed, dds::kProposalTopic);
  dds::TypedWriter<msg::DisturbanceBoundsPubSubType> bounds_writer(typed, dds::kBoundsTopic);
  dds::TypedWriter<msg::CommandPubSubType> command_writer(typed, dds::kCommandTopic);
  dds::TypedWriter<msg::WorldPubSubType> world_writer(typed, dds::kWorldTopic);
  std::vector<std::unique_ptr<RawWriter>> raw_writers;
  const std::vector<std::pair<std::string, std::string>> topics = {
      {dds::kStateTopic, "skyshield::msg::State"}, {dds::kGoalTopic, "skyshield::msg::Goal"},
      {dds::kProposalTopic, "skyshield::msg::ActionProposal"}, {dds::kBoundsTopic, "skyshield::msg::DisturbanceBounds"},
      {dds::kCommandTopic, "skyshield::msg::Command"}, {dds::kWorldTopic, "skyshield::msg::World"}};
  for (const auto& [topic, type] : topics) raw_writers.push_back(std::make_unique<RawWriter>(raw, topic, type));
  std::this_thread::sleep_for(1s);  // discovery

  const uint64_t seq_before = observer.LastStateSeq();
  const loop::StateSample replay = observer.Snapshot(observer.state_samples).front();
  for (int round = 0; round < 20; ++round) {
    const uint64_t now_seq = observer.LastStateSeq();
    // Non-finite, for the right drone and the current step.
    loop::StateSample state = replay;
    state.seq = now_seq + 1;
    state.x(0) = kNaN;
    state_writer.Write(dds::Encode(state));
    loop::CommandSample command;
    command.drone_id = "cf1";
    command.state_seq = now_seq;
    command.u << kNaN, 0.0, 0.0;
    command.source = loop::CommandSource::kPolicy;
    command_writer.Write(dds::Encode(command));
    command.u << 5.0, 0.0, 0.0;  // outside U
    command_writer.Write(dds::Encode(command));
    loop::BoundsSample bounds;
    bounds.drone_id = "cf1";
    bounds.state_seq = now_seq;
    bounds.lower.setConstant(0.1);
    bounds.upper.setConstant(-0.1);  // inverted
    bounds_writer.Write(dds::Encode(bounds));
    loop::ProposalSample proposal;
    proposal.drone_id = "cf1";
    proposal.state_seq = now_seq;
    proposal.u << 0.3, kNaN, 0.0;
    proposal_writer.Write(dds::Encode(proposal));
    loop::GoalSample goal;
    goal.drone_id = "cf1";
    goal.seq = now_seq + 1;
    goal.goal(1) = kNaN;
    goal_writer.Write(dds::Encode(goal));
    loop::WorldSample world;
    world.drone_id = "cf1";
    world.obstacles.push_back(loop::PrismSample{{{0, 0}, {1, 0}}, 0.0, 1.0});  // two vertices
    world_writer.Write(dds::Encode(world));
    // Another drone.
    loop::StateSample other = replay;
    other.drone_id = "intruder";
    other.seq = now_seq + 1;
    state_writer.Write(dds::Encode(other));
    command.drone_id = "intruder";
    command.u = dynamics::QuadrotorParams{}.HoverInput();
    command_writer.Write(dds::Encode(command));
    // A replay of the first state.
    state_writer.Write(dds::Encode(replay));
    // Garbage CDR: a huge string length, and a truncated payload.
    for (auto& writer : raw_writers) {
      writer->Write({0x00, 0x01, 0x00, 0x00, 0xf0, 0xff, 0xff, 0xff, 0x41, 0x42});
      writer->Write({0x00, 0x01, 0x00});
    }
    std::this_thread::sleep_for(50ms);
  }
  // The loop keeps flying after the attack.
  ASSERT_TRUE(observer.WaitFor([&] { return observer.state_samples.back().seq >= seq_before + 100; }, 60s));
  std::this_thread::sleep_for(2500ms);  // two health periods
  const auto health = observer.Health();
  for (const std::string service : {"drone_gateway", "safety_verifier", "policy", "disturbance_predictor", "mission"}) {
    ASSERT_EQ(health.count(service), 1u) << service << " published no health";
    EXPECT_GT(health.at(service).rejected_samples, 0u) << service << ": " << health.at(service).detail;
    EXPECT_TRUE(stack.supervisor().running(service)) << service << " died";
    std::cout << service << ": " << health.at(service).rejected_samples << " rejected; " << health.at(service).detail << '\n';
  }
  // The garbage CDR was counted too, not only the well-formed bad samples.
  const std::string verifier = health.at("safety_verifier").detail;
  const size_t at = verifier.find("malformed=");
  ASSERT_NE(at, std::string::npos) << verifier;
  EXPECT_GT(std::stoul(verifier.substr(at + 10)), 0u) << verifier;
  // Nothing the rogue sent was applied: every applied input after the attack came from the verifier or the
  // gateway's own fail-safe, and is inside U.
  const dynamics::QuadrotorParams p;
  for (const auto& s : observer.Snapshot(observer.state_samples)) {
    if (s.drone_id != "cf1" || !s.x.allFinite()) continue;  // the rogue's own samples, seen by the observer
    EXPECT_TRUE((s.applied.array() >= p.InputLower().array() - 1e-9).all() && (s.applied.array() <= p.InputUpper().array() + 1e-9).all());
  }
  for (const auto& truth : observer.Snapshot(observer.truth_samples)) ASSERT_FALSE(truth.collided);
  stack.Stop();
}

}  // namespace
}  // namespace skyshield::testing
