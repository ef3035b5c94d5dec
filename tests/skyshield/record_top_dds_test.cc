// `skyshield record` and `skyshield top` on a real DDS domain (loopback, a domain of their own): what is
// published is recorded byte-exact and in order, durable topics published before the recorder joined are
// recorded too, --until-complete stops on plan_complete, and top sees the drone.
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "dds/recording_codec.h"
#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "skyshield/record_command.h"
#include "skyshield/top_command.h"

namespace skyshield::cli {
namespace {

using namespace std::chrono_literals;

// A domain per process, away from the other tests' (ctest runs tests in parallel).
int TestDomain(int offset) { return 120 + (static_cast<int>(getpid()) * 2 + offset) % 100; }

dds::Participant::Options ParticipantOptions(int domain) {
  return dds::Participant::Options{domain, dds::QosFilePath(dds::QosFile::kDefault), "skyshield.test.publisher", {}, {}};
}

// A writer reports the match before the reader side has matched the writer: a VOLATILE sample written in
// between is lost (and with KEEP_LAST 1 only the last one is repaired). Give the reader side time to catch up.
void SettleDiscovery() { std::this_thread::sleep_for(500ms); }

loop::StateSample State(uint64_t seq) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.stamp_ns = dds::NowNs();
  s.sim_time_s = 0.02 * static_cast<double>(seq);
  s.x << 0.001 * static_cast<double>(seq), 0.5, 1.0, 0.0, 0.1, 0.0;
  s.applied << 0.31, 0.0, 0.0;
  s.applied_source = seq % 5 == 4 ? loop::CommandSource::kFailsafe : loop::CommandSource::kPolicy;
  return s;
}

TEST(RecordDdsTest, RecordsWhatIsPublishedAndStopsAfterPlanComplete) {
  const int domain = TestDomain(0);
  const std::string path = ::testing::TempDir() + "skyshield_record_dds_" + std::to_string(getpid()) + ".rec";
  dds::Participant participant(ParticipantOptions(domain));
  dds::TypedWriter<msg::WorldPubSubType> world_writer(participant, dds::kWorldTopic);
  dds::TypedWriter<msg::GoalPubSubType> goal_writer(participant, dds::kGoalTopic);
  dds::TypedWriter<msg::StatePubSubType> state_writer(participant, dds::kStateTopic);
  loop::WorldSample world;
  world.drone_id = "cf1";
  world.scenario_name = "canyon";
  world.obstacles.push_back(loop::PrismSample{{{-1.0, 2.0}, {1.0, 2.0}, {1.0, 2.2}, {-1.0, 2.2}}, 0.0, 3.0});
  // Published before the recorder exists: durable, so it must still be recorded.
  ASSERT_TRUE(world_writer.Write(dds::Encode(world)));

  RecordOptions options;
  options.scenario_path = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/canyon.textproto";
  options.out_path = path;
  options.domain_id = domain;
  options.until_complete = true;
  options.duration_s = 60.0;  // a safety net only; plan_complete stops it
  auto loop = std::make_shared<util::EventLoop>();
  std::ostringstream out, err;
  int exit_code = -1;
  std::thread recorder([&] { exit_code = RunRecordCommand(options, out, err, loop); });

  ASSERT_TRUE(state_writer.WaitForReaders(1, 20s));
  ASSERT_TRUE(goal_writer.WaitForReaders(1, 20s));
  SettleDiscovery();
  std::vector<msg::State> sent;
  for (uint64_t k = 0; k < 20; ++k) {
    sent.push_back(dds::Encode(State(k)));
    ASSERT_TRUE(state_writer.Write(sent.back()));
    std::this_thread::sleep_for(5ms);
  }
  loop::GoalSample goal;
  goal.drone_id = "cf1";
  goal.seq = 19;
  goal.plan_complete = true;
  ASSERT_TRUE(goal_writer.Write(dds::Encode(goal)));
  recorder.join();
  EXPECT_EQ(exit_code, 0) << err.str();
  EXPECT_NE(out.str().find("state 20, goal 1,"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("world 1,"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("stopped: plan_complete"), std::string::npos) << out.str();

  const recording::RecordingContents contents = recording::ReadRecording(path);
  EXPECT_EQ(contents.header.drone_id(), "cf1");
  EXPECT_EQ(contents.header.domain_id(), domain);
  EXPECT_EQ(contents.header.scenario_name(), "canyon");
  EXPECT_EQ(contents.header.timing(), recording::proto::TIMING_MODE_LOCKSTEP);
  EXPECT_EQ(contents.header.mode(), recording::proto::SHIELD_MODE_LEARNED);
  EXPECT_EQ(contents.header.magic(), recording::kRecordingMagic);
  EXPECT_FALSE(contents.header.fastdds_version().empty());
  EXPECT_GT(contents.header.start_time_ns(), 0);
  EXPECT_FALSE(contents.header.scenario_text().empty());
  EXPECT_EQ(contents.end, recording::RecordingEnd::kClean);
  std::vector<std::string> state_cdr;
  int worlds = 0;
  for (const auto& s : contents.samples) {
    if (s.topic() == dds::kStateTopic) state_cdr.push_back(s.cdr());
    if (s.topic() == dds::kWorldTopic) ++worlds;
  }
  EXPECT_EQ(worlds, 1);
  ASSERT_EQ(state_cdr.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(state_cdr[i], dds::SerializeCdr<msg::StatePubSubType>(sent[i])) << i;
  std::remove(path.c_str());
}

TEST(TopDdsTest, ShowsThePublishingDrone) {
  const int domain = TestDomain(1);
  dds::Participant participant(ParticipantOptions(domain));
  dds::TypedWriter<msg::StatePubSubType> state_writer(participant, dds::kStateTopic);
  TopOptions options;
  options.domain_id = domain;
  options.interval_s = 60.0;  // one snapshot: when the loop below stops it
  options.once = true;
  auto loop = std::make_shared<util::EventLoop>();
  std::ostringstream out, err;
  int exit_code = -1;
  std::thread top([&] { exit_code = RunTopCommand(options, out, err, loop); });
  ASSERT_TRUE(state_writer.WaitForReaders(1, 20s));
  SettleDiscovery();
  for (uint64_t k = 0; k < 10; ++k) {
    ASSERT_TRUE(state_writer.Write(dds::Encode(State(k))));
    std::this_thread::sleep_for(5ms);
  }
  // Stopped from outside before its interval ended, top shows the interval so far.
  std::this_thread::sleep_for(500ms);
  loop->Stop();
  top.join();
  EXPECT_EQ(exit_code, 0) << err.str();
  EXPECT_NE(out.str().find("drone cf1  state seq 9"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("fail-safe  2 steps in the interval"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace skyshield::cli
