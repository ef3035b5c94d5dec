// dds::CountingPubSubType: a payload the generated type cannot deserialize is counted (Fast DDS drops it before
// any listener, so this count is what `health` reports as malformed); a valid one is not.
#include "dds/counting_pub_sub_type.h"

#include <atomic>
#include <memory>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/msg/skyshieldPubSubTypes.h"

namespace skyshield::dds {
namespace {

msg::State ValidState() {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = 42;
  s.x << 0.1, 0.2, 0.3, 0.0, 0.0, 0.0;
  return Encode(s);
}

TEST(CountingPubSubTypeTest, AValidPayloadIsNotCounted) {
  auto failures = std::make_shared<std::atomic<uint64_t>>(0);
  CountingPubSubType<msg::StatePubSubType> type(failures);
  msg::State in = ValidState();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type.serialize(&in, &payload));
  msg::State out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(failures->load(), 0u);
  EXPECT_EQ(Decode(out).seq, 42u);
  EXPECT_EQ(Decode(out).drone_id, "cf1");
}

TEST(CountingPubSubTypeTest, ATruncatedPayloadIsCountedAndRefused) {
  auto failures = std::make_shared<std::atomic<uint64_t>>(0);
  CountingPubSubType<msg::StatePubSubType> type(failures);
  msg::State in = ValidState();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type.serialize(&in, &payload));
  payload.length = 10;  // the encapsulation header and a few bytes: the string and the arrays are cut off
  msg::State out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
  EXPECT_EQ(failures->load(), 1u);
}

TEST(CountingPubSubTypeTest, GarbageIsCountedEveryTime) {
  auto failures = std::make_shared<std::atomic<uint64_t>>(0);
  CountingPubSubType<msg::StatePubSubType> type(failures);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(64);
  // A CDR little-endian header, then a string length far beyond the payload.
  const uint8_t bytes[] = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 'c', 'f', '1'};
  std::copy(std::begin(bytes), std::end(bytes), payload.data);
  payload.length = sizeof(bytes);
  msg::State out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
  EXPECT_FALSE(type.deserialize(&payload, &out));
  EXPECT_EQ(failures->load(), 2u);
}

}  // namespace
}  // namespace skyshield::dds
