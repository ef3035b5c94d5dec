#include "dds/participant.h"

#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include "dds/qos_profiles.h"

namespace skyshield::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::StatusMask;
using eprosima::fastrtps::types::ReturnCode_t;

std::vector<std::pair<std::string, std::string>> SecurityProperties(const security::IdentityFiles& files) {
  using security::FileUri;
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(files.identity_certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", FileUri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", FileUri(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", FileUri(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", FileUri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

void LoadQosFile(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path) != 0) return;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load QoS profiles from '" + path + "'");
  }
  loaded.insert(path);
}

Participant::Participant(const Options& options) : domain_id_(options.domain_id) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::invalid_argument("DDS domain id must be in [0, 232], got " + std::to_string(options.domain_id));
  }
  const std::string qos_file = options.qos_file.empty() ? QosFilePath(QosFile::kDefault) : options.qos_file;
  LoadQosFile(qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("QoS file '") + qos_file + "' has no participant profile '" + kParticipantProfile + "'");
  }
  if (!options.name.empty()) qos.name(options.name);
  bool secure = false;
  for (const auto& [key, value] : options.properties) {
    // Security settings are this host's business (paths): not announced in discovery.
    const bool security_setting = key.rfind("dds.sec.", 0) == 0;
    secure = secure || security_setting;
    qos.properties().properties().emplace_back(key, value, !security_setting);
  }
  if (!options.statistics_topics.empty()) {
    qos.properties().properties().emplace_back("fastdds.statistics", options.statistics_topics, false);
  }
  peer_log_ = std::make_unique<PeerLog>(options.name.empty() ? std::string("participant") : options.name);
  participant_ = factory->create_participant(options.domain_id, qos, peer_log_.get(), StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options.domain_id) +
                             (secure ? std::string(" with DDS Security (see the log for the plugin's reason)") : std::string()));
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT, nullptr, StatusMask::none());
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT, nullptr, StatusMask::none());
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create a DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

eprosima::fastdds::dds::Publisher& Participant::PublisherIn(const std::string& partition) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& publisher = partition_publishers_[partition];
  if (publisher == nullptr) {
    eprosima::fastdds::dds::PublisherQos qos = eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    publisher = participant_->create_publisher(qos, nullptr, StatusMask::none());
    if (publisher == nullptr) {
      partition_publishers_.erase(partition);
      throw std::runtime_error("cannot create a DDS publisher in partition '" + partition + "'");
    }
  }
  return *publisher;
}

eprosima::fastdds::dds::Subscriber& Participant::SubscriberIn(const std::string& partition) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& subscriber = partition_subscribers_[partition];
  if (subscriber == nullptr) {
    eprosima::fastdds::dds::SubscriberQos qos = eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    subscriber = participant_->create_subscriber(qos, nullptr, StatusMask::none());
    if (subscriber == nullptr) {
      partition_subscribers_.erase(partition);
      throw std::runtime_error("cannot create a DDS subscriber in partition '" + partition + "'");
    }
  }
  return *subscriber;
}

std::shared_ptr<std::atomic<uint64_t>> Participant::MalformedCounter(const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& counter = malformed_[topic];
  if (!counter) counter = std::make_shared<std::atomic<uint64_t>>(0);
  return counter;
}

eprosima::fastdds::dds::Topic& Participant::TopicFor(const std::string& name, eprosima::fastdds::dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("topic '" + name + "' already exists with type " + it->second->get_type_name());
    }
    return *it->second;
  }
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
      participant_->find_type(type.get_type_name()).empty()) {
    throw std::runtime_error("cannot register type " + type.get_type_name());
  }
  eprosima::fastdds::dds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT, nullptr, StatusMask::none());
  if (topic == nullptr) throw std::runtime_error("cannot create topic '" + name + "'");
  topics_[name] = topic;
  return *topic;
}

}  // namespace skyshield::dds
