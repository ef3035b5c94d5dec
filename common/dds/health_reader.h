#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/typed_endpoints.h"

namespace skyshield::dds {

/// Reads `health` in every service's partition (security::kHealthReadPartition) and hands on a report only if its
/// writer publishes in the partition of the service the report names (security::HealthPartition(service)): the
/// report of "safety_verifier" must come from a writer in "skyshield.health.safety_verifier". With DDS Security,
/// access control lets only the holder of that service's certificate write there, so no participant can claim
/// another service's readiness or end of flight; without security it is a claim like any sample. Reports that
/// fail the check are counted (impostors) and logged once per claimed service.
class HealthReader {
 public:
  /// Called on a Fast DDS thread (thread-safe callbacks only) with each bound report.
  using Callback = std::function<void(msg::Health&&)>;

  /// `owner` names the reading process in the log; `profile` as TypedReader's (default: the health reader's).
  /// @throws std::runtime_error if the reader cannot be created.
  HealthReader(Participant& participant, std::string owner, Callback callback, const std::string& profile = "");

  /// Reports refused because their writer was not in the partition of the service they named.
  uint64_t impostors() const { return impostors_.load(std::memory_order_relaxed); }
  int matched_writers() const { return reader_.matched_writers(); }
  uint64_t malformed() const { return reader_.malformed(); }

 private:
  void OnSample(msg::Health&& message, const WriterGuid& writer);

  Participant& participant_;
  std::string owner_;
  Callback callback_;
  std::atomic<uint64_t> impostors_{0};
  std::mutex logged_mutex_;
  std::set<std::string> logged_;
  TypedReader<msg::HealthPubSubType> reader_;
};

}  // namespace skyshield::dds
