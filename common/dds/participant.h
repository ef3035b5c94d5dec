#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/counting_pub_sub_type.h"
#include "dds/peer_log.h"
#include "security/pki_layout.h"

namespace skyshield::dds {

/// One DDS domain participant with one publisher and one subscriber, configured from a QoS XML file
/// (deploy/qos/). Owns every entity created through it: declare it before the readers and writers that use
/// it, so that it outlives them.
///
/// Fast DDS pitfalls handled here (DESIGN §9): the XML file is loaded explicitly before any QoS is read;
/// the participant is created with StatusMask::none() so that no participant listener swallows data.
class Participant {
 public:
  struct Options {
    int domain_id = 0;       ///< 0 … 232 (RTPS port mapping limit)
    std::string qos_file;    ///< XML profile file; empty: deploy/qos/default.xml
    std::string name;        ///< participant name seen by DDS tools, e.g. "skyshield.safety_verifier.cf1"
    /// Properties announced in discovery (propagated: DDS tools such as Fast DDS Monitor show them), e.g.
    /// {"skyshield.service", "safety_verifier"}, {"skyshield.drone_id", "cf1"}, {"skyshield.host", "hostname"}.
    /// Fast DDS's own `dds.sec.*` properties (SecurityProperties) configure DDS Security and are not propagated.
    std::vector<std::pair<std::string, std::string>> properties;
    /// Fast DDS statistics topics to enable (the `fastdds.statistics` property; Debian's build has the module),
    /// e.g. kDefaultStatisticsTopics; empty: none.
    std::string statistics_topics;
  };

  /// The statistics topics `--statistics` enables: latency, throughput, losses and discovery.
  static constexpr const char* kDefaultStatisticsTopics =
      "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;SUBSCRIPTION_THROUGHPUT_TOPIC;"
      "RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;DISCOVERY_TOPIC;"
      "PHYSICAL_DATA_TOPIC";

  /// @throws std::invalid_argument domain id out of range.
  /// @throws std::runtime_error the QoS file cannot be loaded or an entity cannot be created (with security
  ///         properties: also when Fast DDS rejects the security files).
  explicit Participant(const Options& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  /// A publisher / subscriber whose partition is `partition` (a name or an expression such as "a.*"), created on
  /// first use. Partitions are a Publisher / Subscriber QoS in DDS, so endpoints in a partition need their own.
  /// @throws std::runtime_error if Fast DDS cannot create it.
  eprosima::fastdds::dds::Publisher& PublisherIn(const std::string& partition);
  eprosima::fastdds::dds::Subscriber& SubscriberIn(const std::string& partition);
  int domain_id() const { return domain_id_; }
  /// What this participant learnt of its peers (discovered, authenticated, refused): also in the log.
  const PeerLog& peer_log() const { return *peer_log_; }

  /// The topic of that name, created (and its type registered) on first use.
  /// @throws std::runtime_error if the topic cannot be created or exists with another type.
  eprosima::fastdds::dds::Topic& TopicFor(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  /// The topic of that name with the generated type PubSubType, wrapped so that payloads failing to
  /// deserialize are counted (MalformedCounter).
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic& TopicOf(const std::string& name) {
    return TopicFor(name, eprosima::fastdds::dds::TypeSupport(new CountingPubSubType<PubSubType>(MalformedCounter(name))));
  }

  /// Count of payloads on `topic` that failed to deserialize in this participant.
  std::shared_ptr<std::atomic<uint64_t>> MalformedCounter(const std::string& topic);

 private:
  int domain_id_;
  std::unique_ptr<PeerLog> peer_log_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::string, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
  std::map<std::string, std::shared_ptr<std::atomic<uint64_t>>> malformed_;
};

/// DDS Security (README "Security") as participant properties: the dds.sec.* properties of Fast DDS's builtin
/// plugins for these files (URIs file:///abs/path): authentication builtin.PKI-DH (identity CA, certificate,
/// private key), access control builtin.Access-Permissions (permissions CA, governance, permissions), crypto
/// builtin.AES-GCM-GMAC. The files should have been checked first (security::CheckIdentityFiles): Fast DDS only
/// logs why it cannot create a participant.
std::vector<std::pair<std::string, std::string>> SecurityProperties(const security::IdentityFiles& files);

/// Loads a QoS XML file into the process-wide factory once (loading the same file twice is a no-op).
/// @throws std::runtime_error if Fast DDS rejects the file.
void LoadQosFile(const std::string& path);

}  // namespace skyshield::dds
