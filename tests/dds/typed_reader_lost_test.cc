// dds::TypedReader::lost() on a leased DDS domain (loopback, no security): a deep-history reader (the recorder's
// profile) of a loop topic, whose writers keep one sample, loses the samples its writer superseded while the
// reader's thread was held up, and Fast DDS's SAMPLE_LOST status counts each of them. Nothing is lost by a
// reader that keeps up. default.xml (shared memory, data-sharing automatic; one process can load only one of
// the shipped files, their profile names being the same). The writer and the reader are in one process here,
// so Fast DDS's intra-process delivery (the writer's thread running the reader's callback) is switched off:
// between processes, as in a flight, there is none.
#include <atomic>
#include <chrono>
#include <thread>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "domain_lease.h"

namespace skyshield::dds {
namespace {

using namespace std::chrono_literals;

msg::Command CommandFor(uint64_t seq) {
  loop::CommandSample c;
  c.drone_id = "cf1";
  c.state_seq = seq;
  return Encode(c);
}

struct Counts {
  uint64_t taken = 0;
  uint64_t lost = 0;
};

/// Writes `n` commands 1 ms apart to a reader that sleeps `hold` in its callback; returns what it took and lost.
Counts WriteTo(QosFile file, std::chrono::milliseconds hold, int n) {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  skyshield::testing::DomainLease lease;
  Participant writer_side(Participant::Options{lease.id(), QosFilePath(file), "skyshield.test.lost_writer", {}, {}});
  Participant reader_side(Participant::Options{lease.id(), QosFilePath(file), "skyshield.test.lost_reader", {}, {}});
  std::atomic<uint64_t> taken{0};
  TypedReader<msg::CommandPubSubType> reader(reader_side, kCommandTopic, [&](msg::Command&&) {
    std::this_thread::sleep_for(hold);
    taken.fetch_add(1);
  }, kRecordReaderProfile);
  TypedWriter<msg::CommandPubSubType> writer(writer_side, kCommandTopic);  // the loop's profile: KEEP_LAST 1
  EXPECT_TRUE(writer.WaitForReaders(1, 10s));
  EXPECT_TRUE(reader.WaitForWriters(1, 10s));
  std::this_thread::sleep_for(300ms);  // both sides of the match
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(writer.Write(CommandFor(static_cast<uint64_t>(i))));
    std::this_thread::sleep_for(1ms);
  }
  // Until every sample is accounted for (taken or reported lost), or 30 s.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (taken.load() + reader.lost() < static_cast<uint64_t>(n) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  return Counts{taken.load(), reader.lost()};
}

TEST(TypedReaderLost, AReaderThatKeepsUpLosesNothing) {
  const Counts counts = WriteTo(QosFile::kDefault, 0ms, 200);
  EXPECT_EQ(counts.taken, 200u);
  EXPECT_EQ(counts.lost, 0u);
}

TEST(TypedReaderLost, ASlowReaderLosesWhatItsTransportCannotHoldAndEachIsCounted) {
  // What the transport holds (the shared-memory port's queue, a socket buffer) waits for the reader; beyond
  // that a KEEP_LAST 1 writer has nothing left to repair with. 1500 samples written at up to 1000 a second to
  // a reader that takes 100 a second.
  const Counts counts = WriteTo(QosFile::kDefault, 10ms, 1500);
  EXPECT_GT(counts.lost, 0u);
  EXPECT_LT(counts.taken, 1500u);
  EXPECT_EQ(counts.taken + counts.lost, 1500u) << "every sample taken or counted lost";
}

}  // namespace
}  // namespace skyshield::dds
