// dds::HealthReader on a leased DDS domain (loopback, no security): a report is handed on only when its writer
// publishes in the partition of the service it names. A service's HealthPublisher does; a writer in another
// service's partition, or in the default partition, claiming that service, is counted as an impostor.
#include "dds/health_reader.h"

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/health_publisher.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "domain_lease.h"
#include "security/access_table.h"

namespace skyshield::dds {
namespace {

using namespace std::chrono_literals;

Participant::Options OptionsFor(int domain, const std::string& name) {
  return Participant::Options{domain, QosFilePath(QosFile::kDefault), name, {}, {}};
}

msg::Health Claim(const std::string& service, uint64_t seq) {
  loop::HealthReport report;
  report.service = service;
  report.drone_id = "cf1";
  report.seq = seq;
  report.status = loop::HealthStatus::kOk;
  return Encode(report);
}

class Collector {
 public:
  explicit Collector(int domain)
      : participant_(OptionsFor(domain, "skyshield.test.health_reader")),
        reader_(participant_, "test", [this](msg::Health&& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          services_.push_back(m.service().to_string());
        }) {}
  std::vector<std::string> services() {
    std::lock_guard<std::mutex> lock(mutex_);
    return services_;
  }
  const HealthReader& reader() const { return reader_; }

 private:
  Participant participant_;
  std::mutex mutex_;
  std::vector<std::string> services_;
  HealthReader reader_;
};

TEST(HealthReaderTest, TakesAReportOnlyFromTheWriterInTheNamedServicesPartition) {
  skyshield::testing::DomainLease lease;
  Collector collector(lease.id());
  Participant service(OptionsFor(lease.id(), "skyshield.test.verifier"));
  HealthPublisher verifier(service, "safety_verifier", "cf1");
  verifier.MarkReady();

  Participant rogue(OptionsFor(lease.id(), "skyshield.test.rogue"));
  // The policy's partition, and the default one: each claims to be the verifier.
  TypedWriter<msg::HealthPubSubType> in_policy_partition(rogue, kHealthTopic, "",
                                                         &rogue.PublisherIn(security::HealthPartition("policy")));
  TypedWriter<msg::HealthPubSubType> in_default_partition(rogue, kHealthTopic);
  TypedWriter<msg::HealthPubSubType> in_wildcard_partition(rogue, kHealthTopic, "",
                                                           &rogue.PublisherIn(security::kHealthReadPartition));

  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (collector.reader().matched_writers() < 3 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(collector.reader().matched_writers(), 3) << "the verifier's, the policy-partition and the wildcard writer";
  std::this_thread::sleep_for(200ms);

  for (uint64_t seq = 0; seq < 5; ++seq) {
    EXPECT_TRUE(in_policy_partition.Write(Claim("safety_verifier", seq)));
    EXPECT_TRUE(in_default_partition.Write(Claim("safety_verifier", seq)));
    EXPECT_TRUE(in_wildcard_partition.Write(Claim("safety_verifier", seq)));
    loop::HealthReport report;
    report.status = loop::HealthStatus::kOk;
    verifier.Publish(report);
    std::this_thread::sleep_for(20ms);
  }
  const auto until = std::chrono::steady_clock::now() + 5s;
  while ((collector.services().size() < 5 || collector.reader().impostors() < 10) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(200ms);
  // The verifier's five reports, nothing else. The default-partition writer never matches the reader (partitions
  // differ); the policy-partition and wildcard writers match, and their ten claims are refused.
  EXPECT_EQ(collector.services(), std::vector<std::string>(5, "safety_verifier"));
  EXPECT_EQ(collector.reader().impostors(), 10u);
}

TEST(HealthReaderTest, AServiceSpeakingForItselfIsTaken) {
  skyshield::testing::DomainLease lease;
  Collector collector(lease.id());
  Participant rogue(OptionsFor(lease.id(), "skyshield.test.policy"));
  TypedWriter<msg::HealthPubSubType> policy(rogue, kHealthTopic, "", &rogue.PublisherIn(security::HealthPartition("policy")));
  ASSERT_TRUE(policy.WaitForReaders(1, 10s));
  std::this_thread::sleep_for(200ms);
  for (uint64_t seq = 0; seq < 3; ++seq) {
    EXPECT_TRUE(policy.Write(Claim("policy", seq)));
    std::this_thread::sleep_for(20ms);
  }
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (collector.services().size() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(collector.services(), std::vector<std::string>(3, "policy"));
  EXPECT_EQ(collector.reader().impostors(), 0u);
}

}  // namespace
}  // namespace skyshield::dds
