#include "crtp/commander_packets.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "crtp/encode_checks.h"
#include "crtp/little_endian.h"

namespace skyshield::crtp {
namespace {

constexpr size_t kRpytPayloadSize = 14;         // <fffH>
constexpr size_t kFourFloatPayloadSize = 17;    // [type] <ffff>
constexpr size_t kNotifyStopPayloadSize = 5;    // [cmd] <I>

/// Reads four floats at payload[1..16]; false (and *error set) if any is non-finite.
bool LoadFourFiniteFloats(ByteSpan payload, float out[4], const char* what, DecodeError* error) {
  for (int i = 0; i < 4; ++i) {
    out[i] = LoadF32Le(payload.data + 1 + 4 * i);
    if (!std::isfinite(out[i])) {
      *error = DecodeError{DecodeErrorCode::kInvalidField,
                           std::string(what) + ": float " + std::to_string(i) + " is not finite"};
      return false;
    }
  }
  return true;
}

std::vector<uint8_t> EncodeFourFloats(uint8_t type, const double values[4], const char* const names[4]) {
  std::vector<uint8_t> payload;
  payload.reserve(kFourFloatPayloadSize);
  AppendU8(payload, type);
  for (int i = 0; i < 4; ++i) AppendF32Le(payload, RequireFiniteFloat(values[i], names[i]));
  return EncodePacket(Port::kSetpointGeneric, kSetpointChannel, payload);
}

}  // namespace

std::vector<uint8_t> EncodeRpytSetpoint(double roll_deg, double pitch_deg, double yaw_rate_dps, double thrust) {
  const float roll = RequireFiniteFloat(roll_deg, "roll_deg");
  const float pitch = RequireFiniteFloat(pitch_deg, "pitch_deg");
  const float yaw_rate = RequireFiniteFloat(yaw_rate_dps, "yaw_rate_dps");
  RequireFinite(thrust, "thrust");
  const double clamped = std::clamp(thrust, 0.0, static_cast<double>(kMaxThrust));
  const auto thrust_u16 = static_cast<uint16_t>(std::lround(clamped));

  std::vector<uint8_t> payload;
  payload.reserve(kRpytPayloadSize);
  AppendF32Le(payload, roll);
  AppendF32Le(payload, -pitch);  // cflib send_setpoint: struct.pack('<fffH', roll, -pitch, yawrate, thrust)
  AppendF32Le(payload, yaw_rate);
  AppendU16Le(payload, thrust_u16);
  return EncodePacket(Port::kSetpoint, kSetpointChannel, payload);
}

std::vector<uint8_t> EncodeRpytSetpoint(const RpytSetpoint& setpoint) {
  return EncodeRpytSetpoint(setpoint.roll_deg, setpoint.pitch_deg, setpoint.yaw_rate_dps, setpoint.thrust);
}

DecodeResult<RpytSetpoint> DecodeRpytSetpoint(ByteSpan bytes) {
  constexpr const char* kWhat = "RPYT setpoint";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kSetpoint, kSetpointChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadSize(p, kRpytPayloadSize, kWhat, &error)) return error;
  RpytSetpoint setpoint;
  setpoint.roll_deg = LoadF32Le(p.data);
  setpoint.pitch_deg = -LoadF32Le(p.data + 4);
  setpoint.yaw_rate_dps = LoadF32Le(p.data + 8);
  setpoint.thrust = LoadU16Le(p.data + 12);
  if (!std::isfinite(setpoint.roll_deg) || !std::isfinite(setpoint.pitch_deg) ||
      !std::isfinite(setpoint.yaw_rate_dps)) {
    return DecodeError{DecodeErrorCode::kInvalidField, "RPYT setpoint: non-finite angle or rate"};
  }
  return setpoint;
}

std::vector<uint8_t> EncodeStopSetpoint() {
  return EncodePacket(Port::kSetpointGeneric, kSetpointChannel, std::vector<uint8_t>{kGenericTypeStop});
}

DecodeResult<StopSetpoint> DecodeStopSetpoint(ByteSpan bytes) {
  constexpr const char* kWhat = "stop setpoint";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kSetpointGeneric, kSetpointChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), kGenericTypeStop, kWhat, &error)) return error;
  if (!CheckPayloadSize(payload.value(), 1, kWhat, &error)) return error;
  return StopSetpoint{};
}

std::vector<uint8_t> EncodePositionSetpoint(const PositionSetpoint& setpoint) {
  const double values[4] = {setpoint.x_m, setpoint.y_m, setpoint.z_m, setpoint.yaw_deg};
  const char* const names[4] = {"x_m", "y_m", "z_m", "yaw_deg"};
  return EncodeFourFloats(kGenericTypePosition, values, names);
}

DecodeResult<PositionSetpoint> DecodePositionSetpoint(ByteSpan bytes) {
  constexpr const char* kWhat = "position setpoint";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kSetpointGeneric, kSetpointChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  float v[4];
  if (!CheckTypeByte(payload.value(), kGenericTypePosition, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), kFourFloatPayloadSize, kWhat, &error) ||
      !LoadFourFiniteFloats(payload.value(), v, kWhat, &error)) {
    return error;
  }
  return PositionSetpoint{v[0], v[1], v[2], v[3]};
}

std::vector<uint8_t> EncodeVelocityWorldSetpoint(const VelocityWorldSetpoint& setpoint) {
  const double values[4] = {setpoint.vx_mps, setpoint.vy_mps, setpoint.vz_mps, setpoint.yaw_rate_dps};
  const char* const names[4] = {"vx_mps", "vy_mps", "vz_mps", "yaw_rate_dps"};
  return EncodeFourFloats(kGenericTypeVelocityWorld, values, names);
}

DecodeResult<VelocityWorldSetpoint> DecodeVelocityWorldSetpoint(ByteSpan bytes) {
  constexpr const char* kWhat = "velocity world setpoint";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kSetpointGeneric, kSetpointChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  float v[4];
  if (!CheckTypeByte(payload.value(), kGenericTypeVelocityWorld, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), kFourFloatPayloadSize, kWhat, &error) ||
      !LoadFourFiniteFloats(payload.value(), v, kWhat, &error)) {
    return error;
  }
  return VelocityWorldSetpoint{v[0], v[1], v[2], v[3]};
}

std::vector<uint8_t> EncodeNotifySetpointsStop(uint32_t remain_valid_ms) {
  std::vector<uint8_t> payload{kMetaNotifySetpointsStop};
  AppendU32Le(payload, remain_valid_ms);
  return EncodePacket(Port::kSetpointGeneric, kMetaCommandChannel, payload);
}

DecodeResult<NotifySetpointsStop> DecodeNotifySetpointsStop(ByteSpan bytes) {
  constexpr const char* kWhat = "notify setpoints stop";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kSetpointGeneric, kMetaCommandChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), kMetaNotifySetpointsStop, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), kNotifyStopPayloadSize, kWhat, &error)) {
    return error;
  }
  return NotifySetpointsStop{LoadU32Le(payload.value().data + 1)};
}

}  // namespace skyshield::crtp
