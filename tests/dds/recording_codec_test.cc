// The recording codec: every topic type survives loop sample → CDR bytes → loop sample unchanged, the bytes are
// those of the generated PubSubType, and bad records are refused with a reason, never a crash.
#include "dds/recording_codec.h"

#include <random>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"
#include "recording/recording_format.h"

namespace skyshield::dds {
namespace {

// Samples with every field set to a distinct, non-default value.
loop::StateSample AState() {
  loop::StateSample s;
  s.drone_id = "cf7";
  s.seq = 123456789012ULL;
  s.stamp_ns = 1700000000123456789;
  s.sim_time_s = 2469.13578;
  s.x << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  s.attitude_rad << 0.01, -0.02, 3.1;
  s.position_std_m << 1.5e-4, 2.5e-4, 3.5e-4;
  s.source = loop::StateSource::kMocap;
  s.applied << 0.31, -0.05, 0.07;
  s.applied_source = loop::CommandSource::kFailsafe;
  return s;
}

loop::GoalSample AGoal() {
  loop::GoalSample g;
  g.drone_id = "cf7";
  g.seq = 77;
  g.stamp_ns = 1700000000000000077;
  g.goal << 0.0, 1.25, 0.5, 0.01, 0.02, 0.03;
  g.plan_index = 13;
  g.plan_complete = true;
  return g;
}

loop::ProposalSample AProposal() {
  loop::ProposalSample p;
  p.drone_id = "cf7";
  p.state_seq = 78;
  p.stamp_ns = 1700000000000000078;
  p.u << 0.3139, 0.123, -0.321;
  p.policy_version = 4242;
  p.skipped_training_steps = 17;
  p.training_loss = 0.0123;
  return p;
}

loop::BoundsSample ABounds() {
  loop::BoundsSample b;
  b.drone_id = "cf7";
  b.state_seq = 79;
  b.stamp_ns = 1700000000000000079;
  for (int i = 0; i < 6; ++i) {
    b.lower(i) = -0.001 * (i + 1);
    b.upper(i) = 0.002 * (i + 1);
    b.mean(i) = 0.0001 * (i - 3);
    b.std_dev(i) = 0.0003 * (i + 2);
  }
  b.kind = loop::BoundsKind::kWarmup;
  return b;
}

loop::CommandSample ACommand() {
  loop::CommandSample c;
  c.drone_id = "cf7";
  c.state_seq = 80;
  c.stamp_ns = 1700000000000000080;
  c.u << 0.2999999999999, -0.0123456789, 0.0987654321;
  c.source = loop::CommandSource::kBackup;
  c.safe = false;
  c.reason = "not_recoverable";
  c.verdict_step = 4;
  c.verify_time_us = 37.5;
  c.bounds_kind = loop::BoundsKind::kLearned;
  c.proposal_received = true;
  return c;
}

loop::WorldSample AWorld() {
  loop::WorldSample w;
  w.drone_id = "cf7";
  w.seq = 3;
  w.scenario_name = "canyon";
  loop::PrismSample a;
  a.polygon_xy = {{-1.0, 2.0}, {1.0, 2.0}, {1.0, 2.2}, {-1.0, 2.2}};
  a.z_min_m = 0.0;
  a.z_max_m = 3.0;
  loop::PrismSample b;
  b.polygon_xy = {{0.12, 1.4}, {0.5, 1.4}, {0.5, 1.6}};
  b.z_min_m = -0.5;
  b.z_max_m = 2.5;
  w.obstacles = {a, b};
  w.footprint_half_extents_m << 0.05, 0.06, 0.03;
  w.eval_x_min_m = -0.4;
  w.eval_x_max_m = 0.4;
  w.eval_y_min_m = 1.2;
  w.eval_y_max_m = 1.7;
  return w;
}

loop::TruthSample ATruth() {
  loop::TruthSample t;
  t.drone_id = "cf7";
  t.state_seq = 81;
  t.stamp_ns = 1700000000000000081;
  t.true_position_m << 0.11, 1.22, 0.33;
  t.true_velocity_mps << -0.01, 0.02, -0.03;
  t.disturbance_accel_mps2 << 0.5, -0.6, 0.7;
  t.collided = true;
  t.min_clearance_m = -0.004;
  return t;
}

loop::HealthSample AHealth() {
  loop::HealthSample h;
  h.report.service = "safety_verifier";
  h.report.drone_id = "cf7";
  h.report.seq = 12;
  h.report.status = loop::HealthStatus::kDegraded;
  h.report.processed = 1000;
  h.report.rejected_samples = 3;
  h.report.timeouts = 4;
  h.report.failsafes = 5;
  h.report.latency_us_p50 = 12.5;
  h.report.latency_us_p99 = 99.25;
  h.report.detail = "safe=600 replaced=400";
  h.stamp_ns = 1700000000000000082;
  return h;
}

loop::MocapPoseSample AMocapPose() {
  loop::MocapPoseSample m;
  m.drone_id = "cf7";
  m.seq = 90210;
  m.stamp_ns = 1700000000000000083;
  m.position_m << 0.25, -1.5, 0.75;
  m.quaternion_xyzw << 0.5, -0.5, 0.5, 0.5;
  return m;
}

std::vector<loop::LoopSample> OneOfEach() {
  return {AState(), AGoal(), AProposal(), ABounds(), ACommand(), AWorld(), ATruth(), AHealth(), AMocapPose()};
}

void ExpectEqual(const loop::LoopSample& a, const loop::LoopSample& b) {
  ASSERT_EQ(a.index(), b.index());
  if (const auto* s = std::get_if<loop::StateSample>(&a)) {
    const auto& t = std::get<loop::StateSample>(b);
    EXPECT_EQ(s->drone_id, t.drone_id);
    EXPECT_EQ(s->seq, t.seq);
    EXPECT_EQ(s->stamp_ns, t.stamp_ns);
    EXPECT_EQ(s->sim_time_s, t.sim_time_s);
    EXPECT_EQ(s->x, t.x);
    EXPECT_EQ(s->attitude_rad, t.attitude_rad);
    EXPECT_EQ(s->position_std_m, t.position_std_m);
    EXPECT_EQ(s->source, t.source);
    EXPECT_EQ(s->applied, t.applied);
    EXPECT_EQ(s->applied_source, t.applied_source);
  } else if (const auto* g = std::get_if<loop::GoalSample>(&a)) {
    const auto& h = std::get<loop::GoalSample>(b);
    EXPECT_EQ(g->drone_id, h.drone_id);
    EXPECT_EQ(g->seq, h.seq);
    EXPECT_EQ(g->stamp_ns, h.stamp_ns);
    EXPECT_EQ(g->goal, h.goal);
    EXPECT_EQ(g->plan_index, h.plan_index);
    EXPECT_EQ(g->plan_complete, h.plan_complete);
  } else if (const auto* p = std::get_if<loop::ProposalSample>(&a)) {
    const auto& q = std::get<loop::ProposalSample>(b);
    EXPECT_EQ(p->drone_id, q.drone_id);
    EXPECT_EQ(p->state_seq, q.state_seq);
    EXPECT_EQ(p->stamp_ns, q.stamp_ns);
    EXPECT_EQ(p->u, q.u);
    EXPECT_EQ(p->policy_version, q.policy_version);
    EXPECT_EQ(p->skipped_training_steps, q.skipped_training_steps);
    EXPECT_EQ(p->training_loss, q.training_loss);
  } else if (const auto* w = std::get_if<loop::BoundsSample>(&a)) {
    const auto& v = std::get<loop::BoundsSample>(b);
    EXPECT_EQ(w->drone_id, v.drone_id);
    EXPECT_EQ(w->state_seq, v.state_seq);
    EXPECT_EQ(w->stamp_ns, v.stamp_ns);
    EXPECT_EQ(w->lower, v.lower);
    EXPECT_EQ(w->upper, v.upper);
    EXPECT_EQ(w->mean, v.mean);
    EXPECT_EQ(w->std_dev, v.std_dev);
    EXPECT_EQ(w->kind, v.kind);
  } else if (const auto* c = std::get_if<loop::CommandSample>(&a)) {
    const auto& d = std::get<loop::CommandSample>(b);
    EXPECT_EQ(c->drone_id, d.drone_id);
    EXPECT_EQ(c->state_seq, d.state_seq);
    EXPECT_EQ(c->stamp_ns, d.stamp_ns);
    EXPECT_EQ(c->u, d.u);
    EXPECT_EQ(c->source, d.source);
    EXPECT_EQ(c->safe, d.safe);
    EXPECT_EQ(c->reason, d.reason);
    EXPECT_EQ(c->verdict_step, d.verdict_step);
    EXPECT_EQ(c->verify_time_us, d.verify_time_us);
    EXPECT_EQ(c->bounds_kind, d.bounds_kind);
    EXPECT_EQ(c->proposal_received, d.proposal_received);
  } else if (const auto* x = std::get_if<loop::WorldSample>(&a)) {
    const auto& y = std::get<loop::WorldSample>(b);
    EXPECT_EQ(x->drone_id, y.drone_id);
    EXPECT_EQ(x->seq, y.seq);
    EXPECT_EQ(x->scenario_name, y.scenario_name);
    ASSERT_EQ(x->obstacles.size(), y.obstacles.size());
    for (size_t i = 0; i < x->obstacles.size(); ++i) {
      EXPECT_EQ(x->obstacles[i].polygon_xy, y.obstacles[i].polygon_xy);
      EXPECT_EQ(x->obstacles[i].z_min_m, y.obstacles[i].z_min_m);
      EXPECT_EQ(x->obstacles[i].z_max_m, y.obstacles[i].z_max_m);
    }
    EXPECT_EQ(x->footprint_half_extents_m, y.footprint_half_extents_m);
    EXPECT_EQ(x->eval_x_min_m, y.eval_x_min_m);
    EXPECT_EQ(x->eval_x_max_m, y.eval_x_max_m);
    EXPECT_EQ(x->eval_y_min_m, y.eval_y_min_m);
    EXPECT_EQ(x->eval_y_max_m, y.eval_y_max_m);
  } else if (const auto* t = std::get_if<loop::TruthSample>(&a)) {
    const auto& u = std::get<loop::TruthSample>(b);
    EXPECT_EQ(t->drone_id, u.drone_id);
    EXPECT_EQ(t->state_seq, u.state_seq);
    EXPECT_EQ(t->stamp_ns, u.stamp_ns);
    EXPECT_EQ(t->true_position_m, u.true_position_m);
    EXPECT_EQ(t->true_velocity_mps, u.true_velocity_mps);
    EXPECT_EQ(t->disturbance_accel_mps2, u.disturbance_accel_mps2);
    EXPECT_EQ(t->collided, u.collided);
    EXPECT_EQ(t->min_clearance_m, u.min_clearance_m);
  } else if (const auto* m = std::get_if<loop::MocapPoseSample>(&a)) {
    const auto& n = std::get<loop::MocapPoseSample>(b);
    EXPECT_EQ(m->drone_id, n.drone_id);
    EXPECT_EQ(m->seq, n.seq);
    EXPECT_EQ(m->stamp_ns, n.stamp_ns);
    EXPECT_EQ(m->position_m, n.position_m);
    EXPECT_EQ(m->quaternion_xyzw, n.quaternion_xyzw);
  } else {
    const auto& h = std::get<loop::HealthSample>(a);
    const auto& i = std::get<loop::HealthSample>(b);
    EXPECT_EQ(h.stamp_ns, i.stamp_ns);
    EXPECT_EQ(h.report.service, i.report.service);
    EXPECT_EQ(h.report.drone_id, i.report.drone_id);
    EXPECT_EQ(h.report.seq, i.report.seq);
    EXPECT_EQ(h.report.status, i.report.status);
    EXPECT_EQ(h.report.processed, i.report.processed);
    EXPECT_EQ(h.report.rejected_samples, i.report.rejected_samples);
    EXPECT_EQ(h.report.timeouts, i.report.timeouts);
    EXPECT_EQ(h.report.failsafes, i.report.failsafes);
    EXPECT_EQ(h.report.latency_us_p50, i.report.latency_us_p50);
    EXPECT_EQ(h.report.latency_us_p99, i.report.latency_us_p99);
    EXPECT_EQ(h.report.detail, i.report.detail);
  }
}

TEST(RecordingCodecTest, EveryTopicTypeRoundTrips) {
  for (const loop::LoopSample& sample : OneOfEach()) {
    SCOPED_TRACE(loop::TopicOf(sample));
    const recording::proto::RecordedSample recorded = EncodeRecordedSample(sample, 1700000000999999999);
    EXPECT_EQ(recorded.topic(), loop::TopicOf(sample));
    EXPECT_EQ(recorded.type_name(), TypeNameOfTopic(recorded.topic()));
    EXPECT_EQ(recorded.receive_time_ns(), 1700000000999999999);
    EXPECT_EQ(recorded.crc32(), recording::RecordedSampleCrc32(recorded));
    // CDR with its 4-byte encapsulation header (CDR little endian: 00 01 00 00).
    ASSERT_GE(recorded.cdr().size(), 4u);
    EXPECT_EQ(recorded.cdr().substr(0, 2), std::string("\x00\x01", 2));
    std::string error;
    const auto decoded = DecodeRecordedSample(recorded, &error);
    ASSERT_TRUE(decoded.has_value()) << error;
    ExpectEqual(sample, *decoded);
  }
}

TEST(RecordingCodecTest, BytesAreThoseOfTheGeneratedPubSubType) {
  const loop::StateSample state = AState();
  const msg::State message = dds::Encode(state);
  const std::string cdr = SerializeCdr<msg::StatePubSubType>(message);
  EXPECT_EQ(EncodeRecordedSample(state, 1).cdr(), cdr);
  EXPECT_EQ(RecordMessage<msg::StatePubSubType>(dds::kStateTopic, message, 1).cdr(), cdr);
  // And the PubSubType reads them back as the same message.
  msg::State back;
  ASSERT_TRUE(DeserializeCdr<msg::StatePubSubType>(cdr, &back));
  EXPECT_EQ(back, message);
}

TEST(RecordingCodecTest, TopicNamesAreTheBusNames) {
  const std::vector<loop::LoopSample> samples = OneOfEach();
  const std::vector<std::string> expected = {dds::kStateTopic,   dds::kGoalTopic,  dds::kProposalTopic, dds::kBoundsTopic,
                                             dds::kCommandTopic, dds::kWorldTopic, dds::kTruthTopic,    dds::kHealthTopic,
                                             dds::kMocapPoseTopic};
  ASSERT_EQ(samples.size(), expected.size());
  for (size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(loop::TopicOf(samples[i]), expected[i]);
  EXPECT_EQ(TypeNameOfTopic("state"), "skyshield::msg::State");
  EXPECT_EQ(TypeNameOfTopic("action_proposal"), "skyshield::msg::ActionProposal");
  EXPECT_EQ(TypeNameOfTopic("mocap_pose"), "skyshield::msg::MocapPose");
  EXPECT_EQ(TypeNameOfTopic("nonsense"), "");
}

TEST(RecordingCodecTest, DronesAndStampsOfSamples) {
  for (const loop::LoopSample& sample : OneOfEach()) EXPECT_EQ(loop::DroneOf(sample), "cf7") << loop::TopicOf(sample);
  EXPECT_EQ(loop::StampOf(AState()), AState().stamp_ns);
  EXPECT_EQ(loop::StampOf(AHealth()), AHealth().stamp_ns);
  EXPECT_EQ(loop::StampOf(AWorld()), 0);
}

TEST(RecordingCodecTest, UnknownTopicIsRefused) {
  recording::proto::RecordedSample recorded = EncodeRecordedSample(AState(), 1);
  recorded.set_topic("telemetry");
  std::string error;
  EXPECT_FALSE(DecodeRecordedSample(recorded, &error).has_value());
  EXPECT_NE(error.find("unknown topic 'telemetry'"), std::string::npos) << error;
}

TEST(RecordingCodecTest, TypeOfAnotherTopicIsRefused) {
  recording::proto::RecordedSample recorded = EncodeRecordedSample(AState(), 1);
  recorded.set_topic("command");
  std::string error;
  EXPECT_FALSE(DecodeRecordedSample(recorded, &error).has_value());
  EXPECT_NE(error.find("expected 'skyshield::msg::Command'"), std::string::npos) << error;
}

// Property: no prefix of a sample's CDR decodes (each type ends with fields that a cut removes), and random
// bytes never crash the decoder.
TEST(RecordingCodecTest, CutOrRandomBytesAreRefusedWithoutACrash) {
  for (const loop::LoopSample& sample : OneOfEach()) {
    SCOPED_TRACE(loop::TopicOf(sample));
    const recording::proto::RecordedSample whole = EncodeRecordedSample(sample, 1);
    // fastcdr pads to the 4- or 8-byte alignment at the end, so cut past the last real byte.
    for (size_t cut = 0; cut + 8 < whole.cdr().size(); ++cut) {
      recording::proto::RecordedSample cut_sample = whole;
      cut_sample.set_cdr(whole.cdr().substr(0, cut));
      std::string error;
      EXPECT_FALSE(DecodeRecordedSample(cut_sample, &error).has_value()) << "cut at " << cut;
      EXPECT_FALSE(error.empty());
    }
  }
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<loop::LoopSample> samples = OneOfEach();
    recording::proto::RecordedSample recorded = EncodeRecordedSample(samples[static_cast<size_t>(trial) % samples.size()], 1);
    std::string cdr = recorded.cdr();
    for (char& c : cdr) {
      if (rng() % 4 == 0) c = static_cast<char>(rng() & 0xFFu);
    }
    recorded.set_cdr(cdr);
    std::string error;
    (void)DecodeRecordedSample(recorded, &error);  // either outcome; it must return
  }
}

}  // namespace
}  // namespace skyshield::dds
