#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/participant.h"
#include "dds/test_faults.h"
#include "dds/typed_endpoints.h"
#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "util/event_loop.h"

namespace skyshield::dds {

/// The skeleton every service node shares (README "Services"): one event loop on which the DDS-free core runs
/// (so the core needs no locks), the participant, the `health` publisher and its 1 s timer, readiness once a
/// list of endpoints has matched, and wake-ups at the core's next deadline. A node declares it as its first
/// member (its writers and readers use participant(), and must go before it) and only wires samples to its core:
///
///     node_(participant, "policy", config.drone_id),
///     state_reader_(node_, kStateTopic, [this](const loop::StateSample& s) { core_.OnState(s, Clock::now()); }),
///     ...
///     node_.WakeAtDeadline([this] { return core_.NextDeadline(); }, [this] { TryPropose(); });
///     node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
///     node_.AnnounceReadinessWhenMatched({Matched(proposal_writer_), Matched(state_reader_)});
class ServiceNode {
 public:
  using Clock = util::EventLoop::Clock;
  /// True once an endpoint has matched a peer (a writer: a reader; a reader: a writer).
  using MatchCheck = std::function<bool()>;

  /// @throws std::invalid_argument for a bad domain id; std::runtime_error if the participant or the health
  ///         writer cannot be created.
  ServiceNode(const Participant::Options& participant, std::string service, std::string drone_id);
  ServiceNode(const ServiceNode&) = delete;
  ServiceNode& operator=(const ServiceNode&) = delete;

  util::EventLoop& loop() { return loop_; }
  Participant& participant() { return participant_; }
  HealthPublisher& health() { return health_; }
  const std::string& service() const { return service_; }

  /// The core's deadline: `step` (which asks the core whether it has something to do, e.g. Poll) runs after
  /// every sample and timer, and when `next_deadline()` (Clock::time_point::max(): none) has come; the loop
  /// sleeps until the earliest of that deadline, a sample or a timer. See util::EventLoop::SetDeadline.
  void WakeAtDeadline(util::EventLoop::DeadlineSource next_deadline, util::EventLoop::Task step);
  /// Publishes `report()` on `health` every `period` (and on PublishHealth()).
  void PublishHealthEvery(std::chrono::nanoseconds period, std::function<loop::HealthReport()> report);
  /// Publishes the report now (e.g. a last one at stop). No-op before PublishHealthEvery.
  void PublishHealth();
  /// Marks the service ready on `health` (and publishes a report at once) the first time every endpoint has
  /// matched and `also()` holds (dds::AnnounceReadiness): a lockstep gateway waits for that before state(0).
  void AnnounceReadinessWhenMatched(std::vector<MatchCheck> endpoints, std::function<bool()> also = nullptr);

  /// Runs the loop until Stop(). Thread-safe Stop().
  void Run() { loop_.Run(); }
  void Stop() { loop_.Stop(); }
  bool stopped() const { return loop_.stopped(); }

 private:
  std::string service_;
  util::EventLoop loop_;
  Participant participant_;  // before the health writer (and the node's endpoints): destroyed after them
  HealthPublisher health_;
  std::function<loop::HealthReport()> report_;
};

template <typename PubSubType>
ServiceNode::MatchCheck Matched(const TypedWriter<PubSubType>& writer) {
  return [&writer] { return writer.matched_readers() >= 1; };
}
template <typename PubSubType>
ServiceNode::MatchCheck Matched(const TypedReader<PubSubType>& reader) {
  return [&reader] { return reader.matched_writers() >= 1; };
}

/// A reader that decodes each sample on the DDS thread (dds::Decode; not validated: the core checks it) and
/// hands it to `handler` on the node's loop, in arrival order (after DelaySampleForTest: the chaos test's delay,
/// off unless set).
template <typename PubSubType>
class PostingReader : public TypedReader<PubSubType> {
 public:
  using Message = typename PubSubType::type;
  using Sample = decltype(Decode(std::declval<const Message&>()));
  using Handler = std::function<void(const Sample&)>;

  /// @throws std::runtime_error if the reader cannot be created.
  PostingReader(ServiceNode& node, const std::string& topic, Handler handler, const std::string& profile = "")
      : TypedReader<PubSubType>(node.participant(), topic, Forward(node.loop(), std::make_shared<const Handler>(std::move(handler))),
                                profile) {}

 private:
  // The handler is shared, not a member: the base's listener may fire before a member would be constructed.
  static typename TypedReader<PubSubType>::Callback Forward(util::EventLoop& loop, std::shared_ptr<const Handler> handler) {
    return [&loop, handler = std::move(handler)](Message&& message) {
      DelaySampleForTest();  // test-only, off unless SKYSHIELD_TEST_FAULT_DELAY_MS is set (dds/test_faults.h)
      loop.Post([handler, sample = Decode(message)] { (*handler)(sample); });
    };
  }
};

/// PostingReader whose handler also gets the sample's writer (e.g. to accept one mission only).
template <typename PubSubType>
class SourcedPostingReader : public TypedReader<PubSubType> {
 public:
  using Message = typename PubSubType::type;
  using Sample = decltype(Decode(std::declval<const Message&>()));
  using Handler = std::function<void(const Sample&, const WriterGuid&)>;

  /// @throws std::runtime_error if the reader cannot be created.
  SourcedPostingReader(ServiceNode& node, const std::string& topic, Handler handler, const std::string& profile = "")
      : TypedReader<PubSubType>(node.participant(), topic, Forward(node.loop(), std::make_shared<const Handler>(std::move(handler))),
                                profile) {}

 private:
  static typename TypedReader<PubSubType>::SourcedCallback Forward(util::EventLoop& loop, std::shared_ptr<const Handler> handler) {
    return [&loop, handler = std::move(handler)](Message&& message, const WriterGuid& writer) {
      DelaySampleForTest();  // test-only, as PostingReader's
      loop.Post([handler, sample = Decode(message), writer] { (*handler)(sample, writer); });
    };
  }
};

/// A SourcedPostingReader for a topic with exactly one legitimate writer per drone (`state`: the gateway): samples
/// of the first writer heard reach `handler`; every other writer's are refused and counted while that one is
/// alive, i.e. was heard within `silence` (loop::SingleWriterGate on the steady clock); a writer silent longer is
/// taken to be gone (a restart) and the next one heard takes over. Without it, a forged but plausible stream (seq
/// steps within the sequence gates' jump, times advancing) captures every service's sequence gate once it passes
/// the real step (README "Hostile samples and faults").
template <typename PubSubType>
class OneWriterReader : public SourcedPostingReader<PubSubType> {
 public:
  using Sample = typename SourcedPostingReader<PubSubType>::Sample;
  using Handler = std::function<void(const Sample&)>;

  /// @throws std::runtime_error if the reader cannot be created; std::invalid_argument if silence is not positive.
  OneWriterReader(ServiceNode& node, const std::string& topic, Handler handler,
                  std::chrono::milliseconds silence = std::chrono::seconds(1))
      : OneWriterReader(node, topic, std::move(handler), std::make_shared<Refusals>(silence)) {}

  /// Samples refused because another writer held the topic.
  uint64_t refused() const { return refusals_->count.load(std::memory_order_relaxed); }

 private:
  struct Refusals {
    explicit Refusals(std::chrono::milliseconds silence)
        : gate(silence.count() > 0 ? static_cast<uint64_t>(silence.count())
                                   : throw std::invalid_argument("OneWriterReader: silence must be positive")) {}
    loop::SingleWriterGate gate;  ///< used on the loop's thread only
    std::atomic<uint64_t> count{0};
  };
  static uint64_t SteadyMs() {
    return static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
  }
  OneWriterReader(ServiceNode& node, const std::string& topic, Handler handler, std::shared_ptr<Refusals> refusals)
      : SourcedPostingReader<PubSubType>(node, topic,
                                         [refusals, handler = std::move(handler)](const Sample& sample, const WriterGuid& writer) {
                                           if (!refusals->gate.Offer(writer, SteadyMs())) {
                                             refusals->count.fetch_add(1, std::memory_order_relaxed);
                                             return;
                                           }
                                           handler(sample);
                                         }),
        refusals_(std::move(refusals)) {}

  std::shared_ptr<Refusals> refusals_;
};

}  // namespace skyshield::dds
