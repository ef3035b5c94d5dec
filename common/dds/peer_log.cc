#include "dds/peer_log.h"

#include <sstream>

#include <spdlog/spdlog.h>

namespace skyshield::dds {

namespace {

using eprosima::fastrtps::rtps::GUID_t;

WriterGuid GuidBytes(const GUID_t& guid) {
  WriterGuid bytes;
  for (size_t i = 0; i < guid.guidPrefix.size; ++i) bytes[i] = guid.guidPrefix.value[i];
  for (size_t i = 0; i < guid.entityId.size; ++i) bytes[guid.guidPrefix.size + i] = guid.entityId.value[i];
  return bytes;
}

std::string GuidText(const GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

}  // namespace

void PeerLog::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                       eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const std::string name = info.info.m_participantName.to_string();
  const std::string guid = GuidText(info.info.m_guid);
  switch (info.status) {
    case Status::DISCOVERED_PARTICIPANT:
      peers_.fetch_add(1);
      spdlog::debug("{}: DDS peer discovered: '{}' {}", owner_, name, guid);
      break;
    case Status::CHANGED_QOS_PARTICIPANT:
      break;
    case Status::REMOVED_PARTICIPANT:
      peers_.fetch_sub(1);
      spdlog::debug("{}: DDS peer left: '{}' {}", owner_, name, guid);
      break;
    case Status::DROPPED_PARTICIPANT:
      peers_.fetch_sub(1);
      spdlog::warn("{}: DDS peer dropped (lease expired): '{}' {}", owner_, name, guid);
      break;
  }
}

#if HAVE_SECURITY
void PeerLog::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                          eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
  if (info.status == Status::AUTHORIZED_PARTICIPANT) {
    authenticated_.fetch_add(1);
    spdlog::info("{}: DDS peer authenticated: {}", owner_, GuidText(info.guid));
  } else {
    refused_.fetch_add(1);
    spdlog::warn("{}: DDS peer refused (authentication failed): {}", owner_, GuidText(info.guid));
  }
}
#endif

void PeerLog::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                      eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status == Status::DISCOVERED_READER) {
    spdlog::debug("{}: DDS reader discovered: '{}' {}", owner_, info.info.topicName().to_string(),
                  GuidText(info.info.guid()));
  } else if (info.status == Status::REMOVED_READER) {
    spdlog::debug("{}: DDS reader removed: '{}' {}", owner_, info.info.topicName().to_string(),
                  GuidText(info.info.guid()));
  }
}

void PeerLog::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  if (info.info.topicName().to_string() == "health") {
    const WriterGuid writer = GuidBytes(info.info.guid());
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::DISCOVERED_WRITER || info.status == Status::CHANGED_QOS_WRITER) {
      if (health_writer_partitions_.count(writer) != 0 || health_writer_partitions_.size() < kMaxHealthWriters) {
        health_writer_partitions_[writer] = info.info.m_qos.m_partition.getNames();
      } else {
        untracked_health_writers_.fetch_add(1);
      }
    } else {
      health_writer_partitions_.erase(writer);
    }
  }
  if (info.status == Status::DISCOVERED_WRITER) {
    spdlog::debug("{}: DDS writer discovered: '{}' {}", owner_, info.info.topicName().to_string(),
                  GuidText(info.info.guid()));
  } else if (info.status == Status::REMOVED_WRITER) {
    spdlog::debug("{}: DDS writer removed: '{}' {}", owner_, info.info.topicName().to_string(),
                  GuidText(info.info.guid()));
  }
}

bool PeerLog::HealthWriterPublishesIn(const WriterGuid& writer, const std::string& partition) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = health_writer_partitions_.find(writer);
  if (it == health_writer_partitions_.end()) return false;
  for (const std::string& name : it->second) {
    if (name == partition) return true;
  }
  return false;
}

}  // namespace skyshield::dds
