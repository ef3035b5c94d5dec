#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace skyshield::dds {

/// Logs what a participant learns of its peers, so that a pair that never matched can be told from the log:
/// remote participants authenticated (DDS Security's handshake done; info), refused (warn), dropped when their
/// lease expired (warn), discovered and gone (debug), and remote readers and writers discovered (debug). Counts
/// them for health. Debug for the routine events, so that a tool's console (`skyshield experiment`) stays quiet.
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

 private:
  std::string owner_;
  std::atomic<int64_t> peers_{0};
  std::atomic<uint64_t> authenticated_{0};
  std::atomic<uint64_t> refused_{0};
};

}  // namespace skyshield::dds
