// dds::ServiceNode on a real DDS domain (loopback, a leased domain): a PostingReader hands decoded samples to
// the loop in order; the node's step runs after every sample and wakes at a fake core's deadline (no polling);
// readiness is announced on `health` once the endpoints matched; Stop() ends Run().
#include "dds/service_node.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/health_reader.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "domain_lease.h"

namespace skyshield::dds {
namespace {

using namespace std::chrono_literals;
using Clock = ServiceNode::Clock;

Participant::Options OptionsFor(int domain, const std::string& name) {
  return Participant::Options{domain, QosFilePath(QosFile::kDefault), name, {}, {}};
}

loop::StateSample State(uint64_t seq) {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = seq;
  s.x << 0.0, 1.0, 0.5, 0.0, 0.0, 0.0;
  return s;
}

/// A fake core: after each state it wants to act `wait` later (a deadline), like the verifier waiting for its
/// inputs; Poll acts once the deadline has come.
struct FakeCore {
  std::chrono::milliseconds wait{0};
  std::vector<uint64_t> seen;
  std::optional<uint64_t> pending;
  Clock::time_point deadline = Clock::time_point::max();
  std::vector<std::pair<uint64_t, Clock::time_point>> acted;  // (seq, due) per action
  std::vector<Clock::time_point> acted_at;
  int polls = 0;

  void OnState(const loop::StateSample& s) {
    seen.push_back(s.seq);
    pending = s.seq;
    deadline = Clock::now() + wait;
  }
  Clock::time_point NextDeadline() const { return pending ? deadline : Clock::time_point::max(); }
  void Poll() {
    ++polls;
    if (!pending || Clock::now() < deadline) return;
    acted.emplace_back(*pending, deadline);
    acted_at.push_back(Clock::now());
    pending.reset();
  }
};

/// A node as the services build theirs: ServiceNode first, then the endpoints wired to the core.
class FakeNode {
 public:
  FakeNode(int domain, std::chrono::milliseconds wait, size_t stop_after)
      : node_(OptionsFor(domain, "skyshield.test.fake_node"), "fake", "cf1"),
        state_reader_(node_, kStateTopic, [this](const loop::StateSample& s) {
          EXPECT_EQ(std::this_thread::get_id(), loop_thread_);
          core_.OnState(s);
        }) {
    core_.wait = wait;
    node_.WakeAtDeadline([this] { return core_.NextDeadline(); },
                         [this, stop_after] {
                           core_.Poll();
                           if (core_.acted.size() >= stop_after) node_.Stop();
                         });
    node_.PublishHealthEvery(1s, [this] {
      loop::HealthReport r;
      r.status = loop::HealthStatus::kOk;
      r.processed = core_.acted.size();
      return r;
    });
    node_.AnnounceReadinessWhenMatched({Matched(state_reader_)});
  }
  void Run() {
    loop_thread_ = std::this_thread::get_id();
    node_.Run();
  }
  ServiceNode& node() { return node_; }
  const FakeCore& core() const { return core_; }
  const PostingReader<msg::StatePubSubType>& reader() const { return state_reader_; }

 private:
  ServiceNode node_;
  FakeCore core_;
  std::thread::id loop_thread_;
  PostingReader<msg::StatePubSubType> state_reader_;
};

/// The other side of the bus: a state writer and a health reader on a participant of their own.
class Peer {
 public:
  explicit Peer(int domain)
      : participant_(OptionsFor(domain, "skyshield.test.peer")),
        state_writer_(participant_, kStateTopic),
        health_reader_(participant_, "test_peer", [this](msg::Health&& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          health_.push_back(Decode(m));
        }) {}
  TypedWriter<msg::StatePubSubType>& state_writer() { return state_writer_; }
  std::vector<loop::HealthReport> health() {
    std::lock_guard<std::mutex> lock(mutex_);
    return health_;
  }

 private:
  Participant participant_;
  TypedWriter<msg::StatePubSubType> state_writer_;
  std::mutex mutex_;
  std::vector<loop::HealthReport> health_;
  HealthReader health_reader_;
};

TEST(ServiceNodeTest, DeliversSamplesInOrderAndWakesAtTheCoresDeadline) {
  skyshield::testing::DomainLease lease;
  constexpr std::chrono::milliseconds kWait{150};
  FakeNode fake(lease.id(), kWait, 3);
  Peer peer(lease.id());
  ASSERT_TRUE(peer.state_writer().WaitForReaders(1, 10s));
  std::this_thread::sleep_for(300ms);  // let the reader's side of the match settle too
  std::thread writer([&peer] {
    for (uint64_t seq = 0; seq < 3; ++seq) {
      EXPECT_TRUE(peer.state_writer().Write(Encode(State(seq))));
      std::this_thread::sleep_for(400ms);  // > kWait: each state is acted on at its own deadline
    }
  });
  std::atomic<bool> done{false};
  std::thread watchdog([&fake, &done] {
    const auto give_up = Clock::now() + 20s;
    while (!done && Clock::now() < give_up) std::this_thread::sleep_for(10ms);
    fake.node().Stop();
  });
  fake.Run();
  done = true;
  writer.join();
  watchdog.join();

  ASSERT_EQ(fake.core().acted.size(), 3u);
  EXPECT_EQ(fake.core().seen, (std::vector<uint64_t>{0, 1, 2}));
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(fake.core().acted[i].first, i);
    const auto late = fake.core().acted_at[i] - fake.core().acted[i].second;
    EXPECT_GE(late, 0ms);
    EXPECT_LT(late, 50ms) << "state " << i << " acted on "
                          << std::chrono::duration_cast<std::chrono::milliseconds>(late).count() << " ms late";
  }
  // Woken by samples, timers and deadlines only: a 1 ms poll would have asked ~3 * 400 times.
  EXPECT_LT(fake.core().polls, 200);
}

TEST(ServiceNodeTest, AnnouncesReadinessOnHealthOnceItsEndpointsMatched) {
  skyshield::testing::DomainLease lease;
  FakeNode fake(lease.id(), 0ms, 1);
  Peer peer(lease.id());
  std::thread runner([&fake] { fake.Run(); });
  const auto deadline = Clock::now() + 10s;
  bool ready = false;
  std::string detail;
  while (!ready && Clock::now() < deadline) {
    for (const loop::HealthReport& r : peer.health()) {
      if (!ready && r.service == "fake" && r.drone_id == "cf1" && r.status == loop::HealthStatus::kOk) {
        ready = true;
        detail = r.detail;
      }
    }
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(ready);
  // Its one peer (the test's participant), as the participant's discovery counted it; no security here.
  EXPECT_NE(detail.find("DDS peers 1"), std::string::npos) << detail;
  EXPECT_EQ(detail.find("authenticated"), std::string::npos) << detail;
  EXPECT_TRUE(fake.node().health().ready());
  EXPECT_GE(fake.reader().matched_writers(), 1);
  fake.node().Stop();
  runner.join();
  EXPECT_EQ(fake.reader().malformed(), 0u);
}

TEST(ServiceNodeTest, StopEndsRunWithoutAnySample) {
  skyshield::testing::DomainLease lease;
  FakeNode fake(lease.id(), 0ms, 1);
  std::thread stopper([&fake] {
    std::this_thread::sleep_for(100ms);
    fake.node().Stop();
  });
  const auto started = Clock::now();
  fake.Run();
  stopper.join();
  EXPECT_LT(Clock::now() - started, 5s);
  EXPECT_TRUE(fake.core().acted.empty());
}

}  // namespace
}  // namespace skyshield::dds
