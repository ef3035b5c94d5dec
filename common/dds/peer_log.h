#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace skyshield::dds {

/// The DDS writer a sample came from: the 16 bytes of its GUID (SampleInfo::publication_handle).
using WriterGuid = std::array<uint8_t, 16>;

/// Logs what a participant learns of its peers, so that a pair that never matched can be told from the log:
/// remote participants authenticated (DDS Security's handshake done; info), refused (warn), dropped when their
/// lease expired (warn), discovered and gone (debug), and remote readers and writers discovered (debug). Counts
/// them for health. Debug for the routine events, so that a tool's console (`skyshield experiment`) stays quiet.
/// Keeps the partitions of the remote `health` writers (HealthReader binds a report to its writer's partition):
/// Fast DDS 2.9.1 has no DataReader::get_matched_publication_data (RETCODE_UNSUPPORTED), and it announces a
/// writer here before it pairs it with a local reader (PDP::addWriterProxyData, then EDP pairing), so a writer's
/// partitions are known before its first sample.
///
/// Installed with StatusMask::none(): Fast DDS calls the discovery and authentication callbacks whatever the
/// mask, while data and status callbacks stay with the entities' own listeners (DESIGN §9).
class PeerLog : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit PeerLog(std::string owner) : owner_(std::move(owner)) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  /// Remote participants discovered and not gone since.
  int64_t peers() const { return peers_.load(); }
  /// Remote participants whose authentication succeeded / failed (DDS Security only).
  uint64_t authenticated() const { return authenticated_.load(); }
  uint64_t refused() const { return refused_.load(); }

  /// The remote `health` writer `writer` (discovered and not gone) publishes in `partition`, or in a partition
  /// expression that matches only it (exactly: a pattern such as "skyshield.health.*" does not count).
  bool HealthWriterPublishesIn(const WriterGuid& writer, const std::string& partition) const;
  /// Remote health writers not kept because kMaxHealthWriters were known already (their reports are refused).
  uint64_t untracked_health_writers() const { return untracked_health_writers_.load(); }
  /// At most this many remote health writers are kept (a flood of writers cannot grow the table without bound).
  static constexpr size_t kMaxHealthWriters = 1024;

 private:
  std::string owner_;
  std::atomic<int64_t> peers_{0};
  std::atomic<uint64_t> authenticated_{0};
  std::atomic<uint64_t> refused_{0};
  std::atomic<uint64_t> untracked_health_writers_{0};
  mutable std::mutex mutex_;
  std::map<WriterGuid, std::vector<std::string>> health_writer_partitions_;
};

}  // namespace skyshield::dds
