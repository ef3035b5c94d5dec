#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/health_reader.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"

namespace skyshield::testing {

/// A test's own participant on the stack's domain: collects every state, command, bounds, truth and health
/// sample it sees (real DDS), and lets the test wait for conditions on them.
class LoopObserver {
 public:
  LoopObserver(int domain_id, const std::string& qos_file)
      : participant_(dds::Participant::Options{domain_id, qos_file, "skyshield.test_observer", {}, {}}),
        states_(participant_, dds::kStateTopic, [this](msg::State&& m) { Add(state_samples, dds::Decode(m)); },
                dds::kRecordReaderProfile),
        commands_(participant_, dds::kCommandTopic, [this](msg::Command&& m) { Add(command_samples, dds::Decode(m)); },
                  dds::kRecordReaderProfile),
        bounds_(participant_, dds::kBoundsTopic, [this](msg::DisturbanceBounds&& m) { Add(bounds_samples, dds::Decode(m)); },
                dds::kRecordReaderProfile),
        truths_(participant_, dds::kTruthTopic, [this](msg::Truth&& m) { Add(truth_samples, dds::Decode(m)); },
                dds::kRecordReaderProfile),
        health_(participant_, "test_observer", [this](msg::Health&& m) {
          const loop::HealthReport report = dds::Decode(m);
          std::lock_guard<std::mutex> lock(mutex_);
          latest_health[report.service] = report;
          changed_.notify_all();
        }) {}

  ~LoopObserver() {
    stop_announcing_ = true;
    if (announcer_.joinable()) announcer_.join();
  }

  /// Publishes health as service `service` of `drone_id`, ready once the state, command, bounds and truth readers
  /// each have a matched writer, then every 100 ms: a gateway started with `--wait-for ...,<service>` begins
  /// only when this observer can see step 0 (the handshake of `skyshield record --announce-ready`).
  void AnnounceReadyWhenMatched(const std::string& drone_id, const std::string& service = "test_observer") {
    health_publisher_ = std::make_unique<dds::HealthPublisher>(participant_, service, drone_id);
    announcer_ = std::thread([this] {
      while (!stop_announcing_) {
        if (!health_publisher_->ready() && states_.matched_writers() >= 1 && commands_.matched_writers() >= 1 &&
            bounds_.matched_writers() >= 1 && truths_.matched_writers() >= 1) {
          health_publisher_->MarkReady();
        }
        if (health_publisher_->ready()) {
          loop::HealthReport report;
          report.status = loop::HealthStatus::kOk;
          health_publisher_->Publish(std::move(report));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(health_publisher_->ready() ? 100 : 10));
      }
    });
  }

  /// Waits until `predicate` (evaluated under the lock) holds or the timeout passes.
  bool WaitFor(const std::function<bool()>& predicate, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, predicate);
  }

  template <typename T>
  std::vector<T> Snapshot(const std::vector<T>& samples) {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples;
  }

  /// Samples DDS reported lost to this observer's readers (dds::TypedReader::lost): superseded before it took them.
  uint64_t LostCommands() const { return commands_.lost(); }
  uint64_t LostTruths() const { return truths_.lost(); }

  std::map<std::string, loop::HealthReport> Health() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_health;
  }

  uint64_t LastStateSeq() {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_samples.empty() ? 0 : state_samples.back().seq;
  }

  // Guarded by the mutex; read them through Snapshot() or inside WaitFor predicates.
  std::vector<loop::StateSample> state_samples;
  std::vector<loop::CommandSample> command_samples;
  std::vector<loop::BoundsSample> bounds_samples;
  std::vector<loop::TruthSample> truth_samples;
  std::map<std::string, loop::HealthReport> latest_health;

 private:
  template <typename T>
  void Add(std::vector<T>& samples, T&& sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples.push_back(std::move(sample));
    changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  dds::Participant participant_;
  dds::TypedReader<msg::StatePubSubType> states_;
  dds::TypedReader<msg::CommandPubSubType> commands_;
  dds::TypedReader<msg::DisturbanceBoundsPubSubType> bounds_;
  dds::TypedReader<msg::TruthPubSubType> truths_;
  dds::HealthReader health_;
  std::unique_ptr<dds::HealthPublisher> health_publisher_;
  std::atomic<bool> stop_announcing_{false};
  std::thread announcer_;  // last: joined before anything it uses goes
};

}  // namespace skyshield::testing
