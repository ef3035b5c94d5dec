#include "crtp/localization_packets.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "crtp_test_util.h"

namespace skyshield::crtp {
namespace {

using testing::ExpectByteRefused;
using testing::ExpectFixedLayoutRefusals;
using testing::Hex;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
const auto kDecodePosition = [](ByteSpan b) { return DecodeExternalPosition(b); };
const auto kDecodePose = [](ByteSpan b) { return DecodeExternalPose(b); };
const auto kDecodeEmergency = [](ByteSpan b) { return DecodeEmergencyStop(b); };

const char* const kPositionHex = "6C 0000803F 00000040 00004040";  // 1, 2, 3 m
// 1, 2, 3 m; quaternion (0, 0, 0, 1).
const char* const kPoseHex = "6D 08 0000803F 00000040 00004040 00000000 00000000 00000000 0000803F";

TEST(ExternalPosition, Vector) {
  EXPECT_EQ(EncodeExternalPosition(ExternalPosition{1.0f, 2.0f, 3.0f}), Hex(kPositionHex));
  const DecodeResult<ExternalPosition> p = DecodeExternalPosition(AsSpan(Hex(kPositionHex)));
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value().x_m, 1.0f);
  EXPECT_EQ(p.value().y_m, 2.0f);
  EXPECT_EQ(p.value().z_m, 3.0f);
}

TEST(ExternalPosition, Refusals) {
  EXPECT_THROW(EncodeExternalPosition(ExternalPosition{kNaN, 0, 0}), std::invalid_argument);
  ExpectFixedLayoutRefusals(kDecodePosition, Hex(kPositionHex));
  EXPECT_EQ(DecodeExternalPosition(AsSpan(Hex("6C 0000803F 00000040 0000C07F"))).error().code,
            DecodeErrorCode::kInvalidField);  // z NaN
}

TEST(ExternalPose, Vector) {
  EXPECT_EQ(EncodeExternalPose(ExternalPose{1.0f, 2.0f, 3.0f, 0.0f, 0.0f, 0.0f, 1.0f}), Hex(kPoseHex));
  const DecodeResult<ExternalPose> p = DecodeExternalPose(AsSpan(Hex(kPoseHex)));
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value().x_m, 1.0f);
  EXPECT_EQ(p.value().z_m, 3.0f);
  EXPECT_EQ(p.value().qx, 0.0f);
  EXPECT_EQ(p.value().qw, 1.0f);
}

TEST(ExternalPose, RoundTrip) {
  const ExternalPose in{-1.25f, 0.5f, 2.75f, 0.5f, -0.5f, 0.5f, 0.5f};
  const DecodeResult<ExternalPose> out = DecodeExternalPose(AsSpan(EncodeExternalPose(in)));
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out.value().x_m, in.x_m);
  EXPECT_EQ(out.value().qx, in.qx);
  EXPECT_EQ(out.value().qy, in.qy);
  EXPECT_EQ(out.value().qz, in.qz);
  EXPECT_EQ(out.value().qw, in.qw);
}

TEST(ExternalPose, Refusals) {
  EXPECT_THROW(EncodeExternalPose(ExternalPose{0, 0, 0, 0, 0, 0, kNaN}), std::invalid_argument);
  EXPECT_THROW(EncodeExternalPose(ExternalPose{0, 0, 0, 0, 0, 0, 0}), std::invalid_argument);
  ExpectFixedLayoutRefusals(kDecodePose, Hex(kPoseHex));
  ExpectByteRefused(kDecodePose, Hex(kPoseHex), 1, 0x09, DecodeErrorCode::kWrongType);  // EXT_POSE_PACKED
  ExpectByteRefused(kDecodePose, Hex(kPoseHex), 29, 0x7F, DecodeErrorCode::kInvalidField);  // qw → inf
}

TEST(EmergencyStop, Vectors) {
  EXPECT_EQ(EncodeEmergencyStop(), Hex("6D 03"));
  EXPECT_EQ(EncodeEmergencyStopWatchdog(), Hex("6D 04"));
  ASSERT_TRUE(DecodeEmergencyStop(AsSpan(Hex("6D 03"))).ok());
  EXPECT_EQ(DecodeEmergencyStop(AsSpan(Hex("6D 03"))).value(), EmergencyStopKind::kStop);
  EXPECT_EQ(DecodeEmergencyStop(AsSpan(Hex("6D 04"))).value(), EmergencyStopKind::kWatchdog);
}

TEST(EmergencyStop, Refusals) {
  ExpectFixedLayoutRefusals(kDecodeEmergency, Hex("6D 03"));
  ExpectFixedLayoutRefusals(kDecodeEmergency, Hex("6D 04"));
  ExpectByteRefused(kDecodeEmergency, Hex("6D 03"), 1, 0x08, DecodeErrorCode::kWrongType);
  ExpectByteRefused(kDecodeEmergency, Hex("6D 03"), 1, 0x02, DecodeErrorCode::kWrongType);
}

}  // namespace
}  // namespace skyshield::crtp
