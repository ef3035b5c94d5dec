#include "recording/recording_format.h"

#include <gtest/gtest.h>

namespace skyshield::recording {
namespace {

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  // The check value of CRC-32/ISO-HDLC (zlib, PNG, Ethernet) for the ASCII digits 1…9.
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(Crc32(""), 0u);
  // Chaining equals one pass over the concatenation.
  EXPECT_EQ(Crc32("6789", Crc32("12345")), Crc32("123456789"));
}

TEST(Crc32Test, RecordedSampleChecksumCoversEveryField) {
  const proto::RecordedSample base = MakeRecordedSample("state", "skyshield::msg::State", 123456789, std::string("\x00\x01\x02", 3));
  EXPECT_EQ(base.crc32(), RecordedSampleCrc32(base));
  proto::RecordedSample changed = base;
  changed.set_topic("goal");
  EXPECT_NE(RecordedSampleCrc32(changed), base.crc32());
  changed = base;
  changed.set_type_name("skyshield::msg::Goal");
  EXPECT_NE(RecordedSampleCrc32(changed), base.crc32());
  changed = base;
  changed.set_receive_time_ns(123456790);
  EXPECT_NE(RecordedSampleCrc32(changed), base.crc32());
  changed = base;
  changed.set_cdr(std::string("\x00\x01\x03", 3));
  EXPECT_NE(RecordedSampleCrc32(changed), base.crc32());
  // The separators keep "ab"+"c" apart from "a"+"bc".
  EXPECT_NE(RecordedSampleCrc32(MakeRecordedSample("ab", "c", 0, "")), RecordedSampleCrc32(MakeRecordedSample("a", "bc", 0, "")));
  // The stored checksum itself is not an input.
  changed = base;
  changed.set_crc32(0);
  EXPECT_EQ(RecordedSampleCrc32(changed), base.crc32());
}

TEST(ShieldModeTest, NamesRoundTrip) {
  EXPECT_STREQ(ShieldModeName(proto::SHIELD_MODE_LEARNED), "learned");
  EXPECT_STREQ(ShieldModeName(proto::SHIELD_MODE_RESTRICTIVE), "restrictive");
  EXPECT_STREQ(ShieldModeName(proto::SHIELD_MODE_UNSPECIFIED), "unspecified");
  EXPECT_STREQ(ShieldModeName(static_cast<proto::ShieldMode>(42)), "unspecified");
  EXPECT_EQ(ShieldModeFromName("learned"), proto::SHIELD_MODE_LEARNED);
  EXPECT_EQ(ShieldModeFromName("restrictive"), proto::SHIELD_MODE_RESTRICTIVE);
  EXPECT_STREQ(ShieldModeName(proto::SHIELD_MODE_FIXED_BOX), "fixed_box");
  EXPECT_STREQ(ShieldModeName(proto::SHIELD_MODE_LEARNED_CALIBRATED), "learned_calibrated");
  EXPECT_EQ(ShieldModeFromName("fixed_box"), proto::SHIELD_MODE_FIXED_BOX);
  EXPECT_EQ(ShieldModeFromName("learned_calibrated"), proto::SHIELD_MODE_LEARNED_CALIBRATED);
  // Every mode of the scenario has its recording header value, under the same name.
  for (const std::string name : {"restrictive", "learned", "fixed_box", "learned_calibrated"}) {
    EXPECT_EQ(ShieldModeName(ShieldModeFromName(name)), name);
  }
}

TEST(ShieldModeTest, UnknownNameThrows) {
  EXPECT_THROW(ShieldModeFromName("Learned"), std::invalid_argument);
  EXPECT_THROW(ShieldModeFromName("unspecified"), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::recording
