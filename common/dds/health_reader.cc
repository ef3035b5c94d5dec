#include "dds/health_reader.h"

#include <spdlog/spdlog.h>

#include "dds/qos_profiles.h"
#include "security/access_table.h"

namespace skyshield::dds {

HealthReader::HealthReader(Participant& participant, std::string owner, Callback callback, const std::string& profile)
    : participant_(participant),
      owner_(std::move(owner)),
      callback_(std::move(callback)),
      reader_(participant, kHealthTopic,
              TypedReader<msg::HealthPubSubType>::SourcedCallback(
                  [this](msg::Health&& m, const WriterGuid& writer) { OnSample(std::move(m), writer); }),
              profile, &participant.SubscriberIn(security::kHealthReadPartition)) {}

void HealthReader::OnSample(msg::Health&& message, const WriterGuid& writer) {
  const std::string service = message.service().to_string();
  if (participant_.peer_log().HealthWriterPublishesIn(writer, security::HealthPartition(service))) {
    callback_(std::move(message));
    return;
  }
  impostors_.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(logged_mutex_);
  // Once per claimed service, and never more than a few names: a flood of made-up names cannot fill the log.
  if (logged_.size() < 16 && logged_.insert(service).second) {
    spdlog::warn("{}: health of '{}' refused: its writer does not publish in partition '{}' (a participant speaking for "
                 "another service)",
                 owner_, service, security::HealthPartition(service));
  }
}

}  // namespace skyshield::dds
