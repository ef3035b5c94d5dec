// Writes the seed corpora of the two fuzz targets that read CDR bytes, from valid samples:
//   <corpus>/fuzz_cdr_decode/<topic>.cdr   the topic's selector byte (cdr_fuzz_topics.h), then one sample's CDR
//                                          bytes as dds::EncodeRecordedSample writes them (dds::Encode, then
//                                          the generated PubSubType's serialize);
//   <corpus>/fuzz_recording_reader/nine_topics.rec   a recording (recording::RecordingWriter) of those samples.
// Every seed is checked on the way: each sample decodes back (dds::DecodeRecordedSample) and is valid for drone
// "cf1" (loop::Check*), and the recording reads back clean with one sample per topic; otherwise exit 1.
// Usage: fuzz_seed_writer CORPUS_DIR

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdr_fuzz_topics.h"
#include "dds/recording_codec.h"
#include "loop/loop_sample.h"
#include "loop_sample_check.h"
#include "recording/recording_reader.h"
#include "recording/recording_writer.h"

namespace {

using namespace skyshield;

/// One valid sample of drone "cf1" per topic, in kCdrFuzzTopics' order.
std::vector<loop::LoopSample> OneSamplePerTopic() {
  loop::StateSample state;
  state.drone_id = "cf1";
  state.seq = 7;
  state.stamp_ns = 1700000000000000007;
  state.sim_time_s = 0.14;
  state.x << 0.1, -0.2, 0.5, 0.01, -0.02, 0.0;
  state.attitude_rad << 0.01, -0.02, 0.0;
  state.position_std_m << 1e-3, 1e-3, 2e-3;
  state.applied << 0.31, 0.0, 0.01;
  state.applied_source = loop::CommandSource::kPolicy;

  loop::GoalSample goal;
  goal.drone_id = "cf1";
  goal.seq = 1;
  goal.stamp_ns = 1700000000000000001;
  goal.goal << 1.0, 0.0, 0.5, 0.0, 0.0, 0.0;
  goal.plan_index = 1;

  loop::ProposalSample proposal;
  proposal.drone_id = "cf1";
  proposal.state_seq = 7;
  proposal.stamp_ns = 1700000000000000008;
  proposal.u << 0.32, 0.05, -0.05;
  proposal.policy_version = 3;
  proposal.training_loss = 0.01;

  loop::BoundsSample bounds;
  bounds.drone_id = "cf1";
  bounds.state_seq = 7;
  bounds.stamp_ns = 1700000000000000009;
  for (int i = 0; i < 6; ++i) {
    bounds.lower(i) = -0.001 * (i + 1);
    bounds.upper(i) = 0.001 * (i + 1);
    bounds.std_dev(i) = 0.0003;
  }
  bounds.kind = loop::BoundsKind::kLearned;

  loop::CommandSample command;
  command.drone_id = "cf1";
  command.state_seq = 7;
  command.stamp_ns = 1700000000000000010;
  command.u << 0.31, 0.02, -0.01;
  command.source = loop::CommandSource::kPolicy;
  command.safe = true;
  command.reason = "safe";
  command.verify_time_us = 40.0;
  command.bounds_kind = loop::BoundsKind::kLearned;
  command.proposal_received = true;

  loop::WorldSample world;
  world.drone_id = "cf1";
  world.seq = 1;
  world.scenario_name = "fuzz";
  loop::PrismSample wall;
  wall.polygon_xy = {{2.0, -1.0}, {2.5, -1.0}, {2.5, 1.0}, {2.0, 1.0}};
  wall.z_min_m = 0.0;
  wall.z_max_m = 2.0;
  world.obstacles = {wall};
  world.footprint_half_extents_m << 0.1, 0.1, 0.05;
  world.eval_x_min_m = -1.0;
  world.eval_x_max_m = 4.0;
  world.eval_y_min_m = -2.0;
  world.eval_y_max_m = 2.0;

  loop::TruthSample truth;
  truth.drone_id = "cf1";
  truth.state_seq = 7;
  truth.stamp_ns = 1700000000000000011;
  truth.true_position_m << 0.1, -0.2, 0.5;
  truth.true_velocity_mps << 0.01, -0.02, 0.0;
  truth.disturbance_accel_mps2 << 0.1, 0.0, 0.0;
  truth.min_clearance_m = 1.5;

  loop::HealthSample health;
  health.report.service = "safety_verifier";
  health.report.drone_id = "cf1";
  health.report.seq = 3;
  health.report.status = loop::HealthStatus::kOk;
  health.report.processed = 100;
  health.report.latency_us_p50 = 40.0;
  health.report.latency_us_p99 = 90.0;
  health.report.detail = "ok";
  health.stamp_ns = 1700000000000000012;

  loop::MocapPoseSample mocap;
  mocap.drone_id = "cf1";
  mocap.seq = 41;
  mocap.stamp_ns = 1700000000000000013;
  mocap.position_m << 0.4, -0.1, 0.8;
  mocap.quaternion_xyzw << 0.0, 0.0, 0.38268343236508978, 0.92387953251128674;  // 45° about z

  return {state, goal, proposal, bounds, command, world, truth, health, mocap};
}

void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void WriteSeeds(const std::filesystem::path& corpus) {
  const std::filesystem::path cdr_dir = corpus / "fuzz_cdr_decode";
  const std::filesystem::path recording_dir = corpus / "fuzz_recording_reader";
  std::filesystem::create_directories(cdr_dir);
  std::filesystem::create_directories(recording_dir);

  recording::proto::RecordingHeader header;
  header.set_scenario_name("fuzz");
  header.set_drone_id("cf1");
  header.set_mode(recording::proto::SHIELD_MODE_LEARNED);
  recording::RecordingWriter writer((recording_dir / "nine_topics.rec").string(), header);

  int64_t receive_time_ns = 1700000000000001000;
  for (const loop::LoopSample& sample : OneSamplePerTopic()) {
    const recording::proto::RecordedSample recorded = dds::EncodeRecordedSample(sample, receive_time_ns++);
    const std::string topic = loop::TopicOf(sample);
    std::string error;
    const std::optional<loop::LoopSample> decoded = dds::DecodeRecordedSample(recorded, &error);
    if (!decoded) throw std::runtime_error("the " + topic + " seed does not decode: " + error);
    if (const std::optional<std::string> reason = fuzz::CheckLoopSample(*decoded, "cf1")) {
      throw std::runtime_error("the " + topic + " seed is not valid: " + *reason);
    }
    WriteFile(cdr_dir / (topic + ".cdr"), std::string(1, static_cast<char>(fuzz::CdrFuzzSelector(topic))) + recorded.cdr());
    writer.Append(recorded);
  }
  writer.Close();

  const recording::RecordingContents contents = recording::ReadRecording(writer.path());
  if (contents.end != recording::RecordingEnd::kClean || contents.samples.size() != fuzz::kCdrFuzzTopics.size()) {
    throw std::runtime_error("the recording seed reads back " + std::string(recording::ToString(contents.end)) +
                             " with " + std::to_string(contents.samples.size()) + " samples");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  try {
    WriteSeeds(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seed_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
