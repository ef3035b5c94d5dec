// What DDS tools see of a service's participant (README "Monitoring and other DDS vendors"), measured from a
// second, plain Fast DDS participant on a leased domain: the service's name and its propagated properties
// (service, drone id, host), and, with --statistics, the statistics DataWriters Fast DDS Monitor reads; without
// it, none of them.
#include <chrono>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>

#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/service_runtime.h"
#include "domain_lease.h"

namespace skyshield::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

/// Records the remote participants (name → properties) and the topics of the remote writers it discovers.
class Watcher : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& props = participants_[info.info.m_participantName.to_string()];
    for (const auto& p : info.info.m_properties) props[p.first()] = p.second();
  }
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_topics_.insert(info.info.topicName().to_string());
  }
  std::map<std::string, std::map<std::string, std::string>> participants() {
    std::lock_guard<std::mutex> lock(mutex_);
    return participants_;
  }
  bool HasStatisticsWriter() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& t : writer_topics_) {
      if (t.rfind("_fastdds_statistics_", 0) == 0) return true;
    }
    return false;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::map<std::string, std::string>> participants_;
  std::set<std::string> writer_topics_;
};

/// A plain participant with the watcher, on the default profile's transports (loopback).
struct Observer {
  explicit Observer(int domain) {
    Participant::Options options{domain, QosFilePath(QosFile::kDefault), "observer", {}, {}};
    Participant loader(options);  // loads the profiles file (and proves the domain works)
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    factory->get_participant_qos_from_profile(kParticipantProfile, qos);
    participant = factory->create_participant(domain, qos, &watcher, fdds::StatusMask::none());
  }
  ~Observer() {
    if (participant != nullptr) fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  Watcher watcher;
  fdds::DomainParticipant* participant = nullptr;
};

template <typename Predicate>
bool WaitFor(Predicate done, std::chrono::milliseconds timeout = 10s) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return done();
}

TEST(ParticipantDiscovery, ToolsSeeTheServicesNameAndProperties) {
  testing::DomainLease domain;
  Observer observer(domain.id());
  ASSERT_NE(observer.participant, nullptr);
  ServiceOptions service;
  service.domain_id = domain.id();
  service.drone_id = "cf7";
  Participant participant(ParticipantOptionsFor("safety_verifier", service));
  ASSERT_TRUE(WaitFor([&] { return observer.watcher.participants().count("skyshield.safety_verifier.cf7") != 0; }));
  const auto props = observer.watcher.participants().at("skyshield.safety_verifier.cf7");
  EXPECT_EQ(props.count("skyshield.service") ? props.at("skyshield.service") : "", "safety_verifier");
  EXPECT_EQ(props.count("skyshield.drone_id") ? props.at("skyshield.drone_id") : "", "cf7");
  ASSERT_EQ(props.count("skyshield.host"), 1u);
  EXPECT_FALSE(props.at("skyshield.host").empty());
  // Without --statistics, no statistics writer (give discovery the same time as above).
  std::this_thread::sleep_for(1s);
  EXPECT_FALSE(observer.watcher.HasStatisticsWriter());
}

TEST(ParticipantDiscovery, StatisticsEnablesTheStatisticsWriters) {
  testing::DomainLease domain;
  Observer observer(domain.id());
  ASSERT_NE(observer.participant, nullptr);
  ServiceOptions service;
  service.domain_id = domain.id();
  service.statistics = true;
  Participant participant(ParticipantOptionsFor("drone_gateway", service));
  EXPECT_TRUE(WaitFor([&] { return observer.watcher.HasStatisticsWriter(); }));
}

}  // namespace
}  // namespace skyshield::dds
