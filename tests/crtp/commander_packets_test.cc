#include "crtp/commander_packets.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::ExpectByteRefused;
using testing::ExpectFixedLayoutRefusals;
using testing::Hex;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const auto kDecodeRpyt = [](ByteSpan b) { return DecodeRpytSetpoint(b); };
const auto kDecodeStop = [](ByteSpan b) { return DecodeStopSetpoint(b); };
const auto kDecodePosition = [](ByteSpan b) { return DecodePositionSetpoint(b); };
const auto kDecodeVelocity = [](ByteSpan b) { return DecodeVelocityWorldSetpoint(b); };
const auto kDecodeNotify = [](ByteSpan b) { return DecodeNotifySetpointsStop(b); };

// roll 1.0, pitch 2.0 (wire -2.0 = 00 00 00 C0), yaw rate -1.0, thrust 30000 = 0x7530.
const char* const kRpytHex = "3C 0000803F 000000C0 000080BF 3075";

TEST(RpytSetpoint, EncodesLittleEndianWithPitchNegated) {
  EXPECT_EQ(EncodeRpytSetpoint(1.0, 2.0, -1.0, 30000), Hex(kRpytHex));
  EXPECT_EQ(EncodeRpytSetpoint(RpytSetpoint{1.0f, 2.0f, -1.0f, 30000}), Hex(kRpytHex));
  // Pitch 0 goes out as -0.0 (sign bit set), as cflib's `-pitch` of a float 0.0 does.
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, 0), Hex("3C 00000000 00000080 00000000 0000"));
}

TEST(RpytSetpoint, ClampsAndRoundsThrust) {
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, 70000), Hex("3C 00000000 00000080 00000000 60EA"));  // 60000
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, 65535), Hex("3C 00000000 00000080 00000000 60EA"));
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, -5), Hex("3C 00000000 00000080 00000000 0000"));
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, 1000.4), Hex("3C 00000000 00000080 00000000 E803"));
  // Below the firmware's MIN_THRUST the value is sent as given, as cflib does; the firmware turns it into 0.
  EXPECT_EQ(EncodeRpytSetpoint(0, 0, 0, 999), Hex("3C 00000000 00000080 00000000 E703"));
}

TEST(RpytSetpoint, RefusesNonFinite) {
  EXPECT_THROW(EncodeRpytSetpoint(kNaN, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(EncodeRpytSetpoint(0, kInf, 0, 0), std::invalid_argument);
  EXPECT_THROW(EncodeRpytSetpoint(0, 0, -kInf, 0), std::invalid_argument);
  EXPECT_THROW(EncodeRpytSetpoint(0, 0, 0, kNaN), std::invalid_argument);
  EXPECT_THROW(EncodeRpytSetpoint(0, 0, 0, kInf), std::invalid_argument);
  EXPECT_THROW(EncodeRpytSetpoint(1e39, 0, 0, 0), std::invalid_argument);  // beyond binary32
}

TEST(RpytSetpoint, DecodesPhysicalPitch) {
  const DecodeResult<RpytSetpoint> s = DecodeRpytSetpoint(AsSpan(Hex(kRpytHex)));
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s.value().roll_deg, 1.0f);
  EXPECT_EQ(s.value().pitch_deg, 2.0f);
  EXPECT_EQ(s.value().yaw_rate_dps, -1.0f);
  EXPECT_EQ(s.value().thrust, 30000);
}

TEST(RpytSetpoint, RoundTripsRandomSetpoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-30.0f, 30.0f);
  std::uniform_int_distribution<int> thrust(0, kMaxThrust);
  for (int i = 0; i < 200; ++i) {
    const RpytSetpoint in{angle(rng), angle(rng), angle(rng) * 10, static_cast<uint16_t>(thrust(rng))};
    const DecodeResult<RpytSetpoint> out = DecodeRpytSetpoint(AsSpan(EncodeRpytSetpoint(in)));
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out.value().roll_deg, in.roll_deg);
    EXPECT_EQ(out.value().pitch_deg, in.pitch_deg);
    EXPECT_EQ(out.value().yaw_rate_dps, in.yaw_rate_dps);
    EXPECT_EQ(out.value().thrust, in.thrust);
  }
}

TEST(RpytSetpoint, DecodeRefusals) {
  ExpectFixedLayoutRefusals(kDecodeRpyt, Hex(kRpytHex));
  ExpectByteRefused(kDecodeRpyt, Hex(kRpytHex), 4, 0x7F, DecodeErrorCode::kInvalidField);  // roll 1.0 → +inf
  ExpectByteRefused(kDecodeRpyt, Hex("3C 0000807F 00000000 00000000 0000"), 0, 0x3C,
                    DecodeErrorCode::kInvalidField);  // roll = +inf
}

TEST(StopSetpoint, Vector) {
  EXPECT_EQ(EncodeStopSetpoint(), Hex("7C 00"));
  EXPECT_TRUE(DecodeStopSetpoint(AsSpan(Hex("7C 00"))).ok());
  ExpectFixedLayoutRefusals(kDecodeStop, Hex("7C 00"));
  ExpectByteRefused(kDecodeStop, Hex("7C 00"), 1, 0x07, DecodeErrorCode::kWrongType);
}

// x 1.0, y -2.0, z 0.5, yaw 90.0 (0x42B40000).
const char* const kPositionHex = "7C 07 0000803F 000000C0 0000003F 0000B442";

TEST(PositionSetpoint, Vector) {
  EXPECT_EQ(EncodePositionSetpoint(PositionSetpoint{1.0f, -2.0f, 0.5f, 90.0f}), Hex(kPositionHex));
  const DecodeResult<PositionSetpoint> s = DecodePositionSetpoint(AsSpan(Hex(kPositionHex)));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value().x_m, 1.0f);
  EXPECT_EQ(s.value().y_m, -2.0f);
  EXPECT_EQ(s.value().z_m, 0.5f);
  EXPECT_EQ(s.value().yaw_deg, 90.0f);
}

TEST(PositionSetpoint, Refusals) {
  EXPECT_THROW(EncodePositionSetpoint(PositionSetpoint{0, 0, static_cast<float>(kNaN), 0}), std::invalid_argument);
  EXPECT_THROW(EncodePositionSetpoint(PositionSetpoint{0, 0, 0, static_cast<float>(kInf)}), std::invalid_argument);
  ExpectFixedLayoutRefusals(kDecodePosition, Hex(kPositionHex));
  ExpectByteRefused(kDecodePosition, Hex(kPositionHex), 1, 0x08, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodePosition, Hex(kPositionHex), 17, 0xFF, DecodeErrorCode::kInvalidField);  // yaw NaN
}

// vx 0.25, vy 0, vz -0.5, yaw rate 10.0.
const char* const kVelocityHex = "7C 08 0000803E 00000000 000000BF 00002041";

TEST(VelocityWorldSetpoint, Vector) {
  EXPECT_EQ(EncodeVelocityWorldSetpoint(VelocityWorldSetpoint{0.25f, 0.0f, -0.5f, 10.0f}), Hex(kVelocityHex));
  const DecodeResult<VelocityWorldSetpoint> s = DecodeVelocityWorldSetpoint(AsSpan(Hex(kVelocityHex)));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value().vx_mps, 0.25f);
  EXPECT_EQ(s.value().vy_mps, 0.0f);
  EXPECT_EQ(s.value().vz_mps, -0.5f);
  EXPECT_EQ(s.value().yaw_rate_dps, 10.0f);
}

TEST(VelocityWorldSetpoint, Refusals) {
  EXPECT_THROW(EncodeVelocityWorldSetpoint(VelocityWorldSetpoint{static_cast<float>(kNaN), 0, 0, 0}),
               std::invalid_argument);
  ExpectFixedLayoutRefusals(kDecodeVelocity, Hex(kVelocityHex));
  ExpectByteRefused(kDecodeVelocity, Hex(kVelocityHex), 1, 0x07, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodeVelocity, Hex(kVelocityHex), 5, 0x7F, DecodeErrorCode::kInvalidField);
}

TEST(NotifySetpointsStop, Vector) {
  EXPECT_EQ(EncodeNotifySetpointsStop(100), Hex("7D 00 64000000"));
  EXPECT_EQ(EncodeNotifySetpointsStop(0x12345678), Hex("7D 00 78563412"));
  const DecodeResult<NotifySetpointsStop> s = DecodeNotifySetpointsStop(AsSpan(Hex("7D 00 78563412")));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value().remain_valid_ms, 0x12345678u);
  ExpectFixedLayoutRefusals(kDecodeNotify, Hex("7D 00 64000000"));
  ExpectByteRefused(kDecodeNotify, Hex("7D 00 64000000"), 1, 0x01, DecodeErrorCode::kWrongType);
}

TEST(GenericSetpoints, DecodersRefuseEachOther) {
  EXPECT_EQ(DecodePositionSetpoint(AsSpan(Hex(kVelocityHex))).error().code, DecodeErrorCode::kWrongType);
  EXPECT_EQ(DecodeVelocityWorldSetpoint(AsSpan(Hex(kPositionHex))).error().code, DecodeErrorCode::kWrongType);
  EXPECT_EQ(DecodeStopSetpoint(AsSpan(Hex(kPositionHex))).error().code, DecodeErrorCode::kWrongType);
  EXPECT_EQ(DecodeNotifySetpointsStop(AsSpan(Hex("7C 00 64000000"))).error().code, DecodeErrorCode::kWrongChannel);
  EXPECT_EQ(DecodeRpytSetpoint(AsSpan(Hex(kPositionHex))).error().code, DecodeErrorCode::kWrongPort);
}

}  // namespace
}  // namespace skyshield::crtp
