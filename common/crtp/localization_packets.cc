#include "crtp/localization_packets.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "crtp/encode_checks.h"
#include "crtp/little_endian.h"

namespace skyshield::crtp {
namespace {

constexpr size_t kPositionPayloadSize = 12;  // <fff>
constexpr size_t kPosePayloadSize = 29;      // [type] <fffffff>

/// Loads `count` floats from `p`; false (and *error set) if any is non-finite.
bool LoadFiniteFloats(const uint8_t* p, int count, float* out, const char* what, DecodeError* error) {
  for (int i = 0; i < count; ++i) {
    out[i] = LoadF32Le(p + 4 * i);
    if (!std::isfinite(out[i])) {
      *error = DecodeError{DecodeErrorCode::kInvalidField,
                           std::string(what) + ": float " + std::to_string(i) + " is not finite"};
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<uint8_t> EncodeExternalPosition(const ExternalPosition& position) {
  std::vector<uint8_t> payload;
  payload.reserve(kPositionPayloadSize);
  AppendF32Le(payload, RequireFiniteFloat(position.x_m, "x_m"));
  AppendF32Le(payload, RequireFiniteFloat(position.y_m, "y_m"));
  AppendF32Le(payload, RequireFiniteFloat(position.z_m, "z_m"));
  return EncodePacket(Port::kLocalization, kLocalizationPositionChannel, payload);
}

DecodeResult<ExternalPosition> DecodeExternalPosition(ByteSpan bytes) {
  constexpr const char* kWhat = "external position";
  const DecodeResult<ByteSpan> payload =
      DecodePayload(bytes, Port::kLocalization, kLocalizationPositionChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  float v[3];
  if (!CheckPayloadSize(payload.value(), kPositionPayloadSize, kWhat, &error) ||
      !LoadFiniteFloats(payload.value().data, 3, v, kWhat, &error)) {
    return error;
  }
  return ExternalPosition{v[0], v[1], v[2]};
}

std::vector<uint8_t> EncodeExternalPose(const ExternalPose& pose) {
  const double values[7] = {pose.x_m, pose.y_m, pose.z_m, pose.qx, pose.qy, pose.qz, pose.qw};
  const char* const names[7] = {"x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"};
  std::vector<uint8_t> payload;
  payload.reserve(kPosePayloadSize);
  AppendU8(payload, kLocalizationTypeExternalPose);
  for (int i = 0; i < 7; ++i) AppendF32Le(payload, RequireFiniteFloat(values[i], names[i]));
  if (pose.qx == 0 && pose.qy == 0 && pose.qz == 0 && pose.qw == 0) {
    throw std::invalid_argument("external pose quaternion is all zero (not a rotation)");
  }
  return EncodePacket(Port::kLocalization, kLocalizationGenericChannel, payload);
}

DecodeResult<ExternalPose> DecodeExternalPose(ByteSpan bytes) {
  constexpr const char* kWhat = "external pose";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLocalization, kLocalizationGenericChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  float v[7];
  if (!CheckTypeByte(payload.value(), kLocalizationTypeExternalPose, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), kPosePayloadSize, kWhat, &error) ||
      !LoadFiniteFloats(payload.value().data + 1, 7, v, kWhat, &error)) {
    return error;
  }
  return ExternalPose{v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
}

std::vector<uint8_t> EncodeEmergencyStop() {
  return EncodePacket(Port::kLocalization, kLocalizationGenericChannel,
                      std::vector<uint8_t>{kLocalizationTypeEmergencyStop});
}

std::vector<uint8_t> EncodeEmergencyStopWatchdog() {
  return EncodePacket(Port::kLocalization, kLocalizationGenericChannel,
                      std::vector<uint8_t>{kLocalizationTypeEmergencyStopWatchdog});
}

DecodeResult<EmergencyStopKind> DecodeEmergencyStop(ByteSpan bytes) {
  constexpr const char* kWhat = "emergency stop";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLocalization, kLocalizationGenericChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadMinimum(p, 1, kWhat, &error)) return error;
  if (p.data[0] != kLocalizationTypeEmergencyStop && p.data[0] != kLocalizationTypeEmergencyStopWatchdog) {
    return DecodeError{DecodeErrorCode::kWrongType,
                       std::string(kWhat) + ": type byte " + std::to_string(p.data[0]) + ", expected 3 or 4"};
  }
  if (!CheckPayloadSize(p, 1, kWhat, &error)) return error;
  return static_cast<EmergencyStopKind>(p.data[0]);
}

}  // namespace skyshield::crtp
