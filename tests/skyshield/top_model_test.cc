// `skyshield top`'s aggregation on synthetic samples: rates per interval, latency percentiles, verdict and
// bounds-kind shares, fail-safe steps, latest health, per-drone separation, interval reset vs totals.
#include "skyshield/top_model.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace skyshield::cli {
namespace {

constexpr int64_t kT0 = 1700000000000000000;
constexpr int64_t kSecond = 1000000000;
constexpr int64_t kMs = 1000000;

loop::StateSample State(const std::string& drone, uint64_t seq, int64_t stamp_ns, loop::CommandSource applied) {
  loop::StateSample s;
  s.drone_id = drone;
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.applied_source = applied;
  return s;
}

loop::CommandSample Command(uint64_t seq, bool safe, loop::CommandSource source, const std::string& reason, int64_t stamp_ns) {
  loop::CommandSample c;
  c.drone_id = "cf1";
  c.state_seq = seq;
  c.stamp_ns = stamp_ns;
  c.safe = safe;
  c.source = source;
  c.reason = reason;
  return c;
}

loop::BoundsSample Bounds(uint64_t seq, loop::BoundsKind kind, int64_t stamp_ns) {
  loop::BoundsSample b;
  b.drone_id = "cf1";
  b.state_seq = seq;
  b.stamp_ns = stamp_ns;
  b.kind = kind;
  return b;
}

const TopTopicStats& Topic(const TopDroneView& drone, const std::string& name) {
  for (const auto& t : drone.topics) {
    if (t.topic == name) return t;
  }
  throw std::logic_error("no topic " + name);
}

TEST(TopModelTest, RatesAndLatencyOverOneInterval) {
  TopModel model(kT0);
  // 50 states in 1 s; state i arrives i+1 ms after its stamp: latencies 1 … 50 ms.
  for (int i = 0; i < 50; ++i) {
    const int64_t stamp = kT0 + i * 20 * kMs;
    model.Add(State("cf1", static_cast<uint64_t>(i), stamp, loop::CommandSource::kPolicy), stamp + (i + 1) * kMs);
  }
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  EXPECT_DOUBLE_EQ(s.interval_s, 1.0);
  ASSERT_EQ(s.drones.size(), 1u);
  const TopDroneView& d = s.drones[0];
  EXPECT_EQ(d.drone_id, "cf1");
  ASSERT_EQ(d.topics.size(), TopTopics().size());
  const TopTopicStats& state = Topic(d, "state");
  EXPECT_EQ(state.interval_samples, 50u);
  EXPECT_DOUBLE_EQ(state.rate_hz, 50.0);
  // Nearest rank: p50 of 1…50 is the 25th value, p99 the 50th.
  ASSERT_TRUE(state.latency_ms_p50.has_value());
  EXPECT_NEAR(*state.latency_ms_p50, 25.0, 1e-9);
  EXPECT_NEAR(*state.latency_ms_p99, 50.0, 1e-9);
  EXPECT_EQ(d.last_state_seq, 49u);
  // Topics without samples: rate 0, no latency.
  EXPECT_EQ(Topic(d, "command").rate_hz, 0.0);
  EXPECT_FALSE(Topic(d, "command").latency_ms_p50.has_value());
}

TEST(TopModelTest, RateUsesTheIntervalLength) {
  TopModel model(kT0);
  for (int i = 0; i < 10; ++i) model.Add(State("cf1", static_cast<uint64_t>(i), kT0, loop::CommandSource::kPolicy), kT0 + kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + 2 * kSecond);  // 10 samples in 2 s
  EXPECT_DOUBLE_EQ(Topic(s.drones[0], "state").rate_hz, 5.0);
}

TEST(TopModelTest, CommandSharesSourcesAndReasons) {
  TopModel model(kT0);
  uint64_t seq = 0;
  for (int i = 0; i < 30; ++i) model.Add(Command(seq++, true, loop::CommandSource::kPolicy, "safe", kT0), kT0 + kMs);
  for (int i = 0; i < 15; ++i) model.Add(Command(seq++, false, loop::CommandSource::kBackup, "obstacle", kT0), kT0 + kMs);
  for (int i = 0; i < 5; ++i) model.Add(Command(seq++, false, loop::CommandSource::kBackup, "no_proposal", kT0), kT0 + kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  const TopCommandStats& c = s.drones[0].commands_interval;
  EXPECT_EQ(c.commands, 50u);
  EXPECT_DOUBLE_EQ(c.safe_share(), 0.6);
  EXPECT_DOUBLE_EQ(c.replaced_share(), 0.4);
  EXPECT_EQ(c.by_source.at("policy"), 30u);
  EXPECT_EQ(c.by_source.at("backup"), 20u);
  EXPECT_EQ(c.by_reason.at("obstacle"), 15u);
  EXPECT_EQ(c.by_reason.at("no_proposal"), 5u);
  EXPECT_EQ(c.by_reason.at("safe"), 30u);
  EXPECT_EQ(s.drones[0].commands_total.commands, 50u);
}

TEST(TopModelTest, NoCommandsMeansZeroShares) {
  TopCommandStats none;
  EXPECT_EQ(none.safe_share(), 0.0);
  EXPECT_EQ(none.replaced_share(), 0.0);
  TopBoundsStats no_bounds;
  EXPECT_EQ(no_bounds.share("learned"), 0.0);
}

TEST(TopModelTest, BoundsKindShares) {
  TopModel model(kT0);
  for (int i = 0; i < 6; ++i) model.Add(Bounds(static_cast<uint64_t>(i), loop::BoundsKind::kLearned, kT0), kT0 + kMs);
  for (int i = 6; i < 8; ++i) model.Add(Bounds(static_cast<uint64_t>(i), loop::BoundsKind::kWarmup, kT0), kT0 + kMs);
  for (int i = 8; i < 10; ++i) model.Add(Bounds(static_cast<uint64_t>(i), loop::BoundsKind::kWorstCase, kT0), kT0 + kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  const TopBoundsStats& b = s.drones[0].bounds_interval;
  EXPECT_EQ(b.bounds, 10u);
  EXPECT_DOUBLE_EQ(b.share("learned"), 0.6);
  EXPECT_DOUBLE_EQ(b.share("warmup"), 0.2);
  EXPECT_DOUBLE_EQ(b.share("worst_case"), 0.2);
  EXPECT_DOUBLE_EQ(b.share("nonsense"), 0.0);
}

TEST(TopModelTest, FailsafeStepsCountStatesFlownByTheGatewayHold) {
  TopModel model(kT0);
  const loop::CommandSource sources[] = {loop::CommandSource::kNone, loop::CommandSource::kPolicy, loop::CommandSource::kFailsafe,
                                         loop::CommandSource::kFailsafe, loop::CommandSource::kBackup};
  uint64_t seq = 0;
  for (const auto source : sources) model.Add(State("cf1", seq++, kT0, source), kT0 + kMs);
  TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  EXPECT_EQ(s.drones[0].failsafe_steps_interval, 2u);
  EXPECT_EQ(s.drones[0].failsafe_steps_total, 2u);
  model.Add(State("cf1", seq++, kT0 + kSecond, loop::CommandSource::kFailsafe), kT0 + kSecond + kMs);
  s = model.TakeSnapshot(kT0 + 2 * kSecond);
  EXPECT_EQ(s.drones[0].failsafe_steps_interval, 1u);
  EXPECT_EQ(s.drones[0].failsafe_steps_total, 3u);
}

TEST(TopModelTest, NextIntervalStartsFromZeroButTotalsAccumulate) {
  TopModel model(kT0);
  for (int i = 0; i < 50; ++i) model.Add(Command(static_cast<uint64_t>(i), true, loop::CommandSource::kPolicy, "safe", kT0), kT0 + kMs);
  (void)model.TakeSnapshot(kT0 + kSecond);
  for (int i = 0; i < 10; ++i) {
    model.Add(Command(static_cast<uint64_t>(50 + i), false, loop::CommandSource::kBackup, "obstacle", kT0 + kSecond), kT0 + kSecond + kMs);
  }
  const TopSnapshot s = model.TakeSnapshot(kT0 + 2 * kSecond);
  const TopDroneView& d = s.drones[0];
  EXPECT_EQ(Topic(d, "command").interval_samples, 10u);
  EXPECT_EQ(Topic(d, "command").total_samples, 60u);
  EXPECT_DOUBLE_EQ(Topic(d, "command").rate_hz, 10.0);
  EXPECT_EQ(d.commands_interval.commands, 10u);
  EXPECT_DOUBLE_EQ(d.commands_interval.replaced_share(), 1.0);
  EXPECT_EQ(d.commands_total.commands, 60u);
  EXPECT_DOUBLE_EQ(d.commands_total.safe_share(), 50.0 / 60.0);
  // An interval without samples of a topic: rate 0 and no latency, total kept.
  const TopSnapshot empty = model.TakeSnapshot(kT0 + 3 * kSecond);
  EXPECT_EQ(Topic(empty.drones[0], "command").rate_hz, 0.0);
  EXPECT_FALSE(Topic(empty.drones[0], "command").latency_ms_p50.has_value());
  EXPECT_EQ(Topic(empty.drones[0], "command").total_samples, 60u);
}

TEST(TopModelTest, DronesAreSeparate) {
  TopModel model(kT0);
  for (int i = 0; i < 20; ++i) model.Add(State("cf1", static_cast<uint64_t>(i), kT0, loop::CommandSource::kPolicy), kT0 + kMs);
  for (int i = 0; i < 5; ++i) model.Add(State("cf2", static_cast<uint64_t>(i), kT0, loop::CommandSource::kFailsafe), kT0 + kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  ASSERT_EQ(s.drones.size(), 2u);
  EXPECT_EQ(s.drones[0].drone_id, "cf1");
  EXPECT_EQ(s.drones[1].drone_id, "cf2");
  EXPECT_DOUBLE_EQ(Topic(s.drones[0], "state").rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(Topic(s.drones[1], "state").rate_hz, 5.0);
  EXPECT_EQ(s.drones[0].failsafe_steps_interval, 0u);
  EXPECT_EQ(s.drones[1].failsafe_steps_interval, 5u);
}

TEST(TopModelTest, LatestHealthPerServiceWithItsAge) {
  TopModel model(kT0);
  loop::HealthSample h;
  h.report.service = "safety_verifier";
  h.report.drone_id = "cf1";
  h.report.processed = 10;
  h.stamp_ns = kT0;
  model.Add(h, kT0 + kMs);
  h.report.processed = 20;
  h.report.status = loop::HealthStatus::kDegraded;
  h.stamp_ns = kT0 + 100 * kMs;
  model.Add(h, kT0 + 200 * kMs);
  loop::HealthSample gateway;
  gateway.report.service = "drone_gateway";
  gateway.report.drone_id = "cf1";
  gateway.report.detail = "step=12";
  gateway.stamp_ns = kT0 + 300 * kMs;
  model.Add(gateway, kT0 + 300 * kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  const TopDroneView& d = s.drones[0];
  ASSERT_EQ(d.health.size(), 2u);
  EXPECT_EQ(d.health[0].report.service, "drone_gateway");
  EXPECT_EQ(d.health[0].report.detail, "step=12");
  EXPECT_NEAR(d.health[0].age_s, 0.7, 1e-9);
  EXPECT_EQ(d.health[1].report.service, "safety_verifier");
  EXPECT_EQ(d.health[1].report.processed, 20u);
  EXPECT_EQ(d.health[1].report.status, loop::HealthStatus::kDegraded);
  EXPECT_NEAR(d.health[1].age_s, 0.8, 1e-9);
  EXPECT_NEAR(*Topic(d, "health").latency_ms_p99, 100.0, 1e-9);
}

TEST(TopModelTest, WorldHasNoLatency) {
  TopModel model(kT0);
  loop::WorldSample w;
  w.drone_id = "cf1";
  model.Add(w, kT0 + kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  EXPECT_EQ(Topic(s.drones[0], "world").interval_samples, 1u);
  EXPECT_FALSE(Topic(s.drones[0], "world").latency_ms_p50.has_value());
}

TEST(TopModelTest, SnapshotTimeMustAdvance) {
  TopModel model(kT0);
  EXPECT_THROW(model.TakeSnapshot(kT0), std::invalid_argument);
  (void)model.TakeSnapshot(kT0 + kSecond);
  EXPECT_THROW(model.TakeSnapshot(kT0 + kSecond - 1), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::cli

namespace skyshield::cli {
namespace {

// Before: top showed whatever arrived (a NaN state, a made-up drone per sample, a reason per sample) and a
// stamp of INT64_MIN overflowed the latency's subtraction.
TEST(TopModelHostileTest, InvalidSamplesAndFloodsOfIdsAreCountedNotShown) {
  TopModel model(kT0);
  loop::StateSample nan = State("cf1", 1, kT0, loop::CommandSource::kPolicy);
  nan.x(0) = std::numeric_limits<double>::quiet_NaN();
  model.Add(nan, kT0 + kMs);
  for (int i = 0; i < 40; ++i) model.Add(State("drone" + std::to_string(i), 1, kT0, loop::CommandSource::kPolicy), kT0 + kMs);
  for (int i = 0; i < 100; ++i) {
    model.Add(Command(1, false, loop::CommandSource::kBackup, "reason" + std::to_string(i), kT0), kT0 + kMs);
  }
  model.Add(State("drone0", 2, std::numeric_limits<int64_t>::min(), loop::CommandSource::kPolicy), kT0 + 2 * kMs);
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  EXPECT_EQ(s.drones.size(), TopModel::kMaxDrones);
  EXPECT_EQ(s.rejected_samples, 1u);
  // 40 drones offered: 16 kept; the commands name "cf1", a 17th drone: dropped too.
  EXPECT_EQ(s.dropped_drones_samples, 40u - TopModel::kMaxDrones + 100u);
  for (const TopDroneView& d : s.drones) {
    for (const auto& t : d.topics) {
      if (t.latency_ms_p99) {
        EXPECT_TRUE(std::isfinite(*t.latency_ms_p99)) << d.drone_id << " " << t.topic;
      }
    }
  }
}

TEST(TopModelHostileTest, ReasonsBeyondTheLimitCountAsOther) {
  TopModel model(kT0);
  for (int i = 0; i < 100; ++i) {
    model.Add(Command(1, false, loop::CommandSource::kBackup, "reason" + std::to_string(i), kT0), kT0 + kMs);
  }
  const TopSnapshot s = model.TakeSnapshot(kT0 + kSecond);
  ASSERT_EQ(s.drones.size(), 1u);
  const auto& reasons = s.drones[0].commands_total.by_reason;
  EXPECT_EQ(reasons.size(), TopModel::kMaxKinds + 1);
  EXPECT_EQ(reasons.at("other"), 100u - TopModel::kMaxKinds);
}

}  // namespace
}  // namespace skyshield::cli
