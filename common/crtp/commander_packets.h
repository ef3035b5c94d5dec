#pragma once

// Setpoint packets: the legacy roll-pitch-yawrate-thrust commander (port 3) and the generic commander (port 7).
//
// Sources relied on (Bitcraze):
//  - firmware src/modules/src/crtp_commander_rpyt.c: struct CommanderCrtpLegacyValues <fffH> (roll deg,
//    pitch deg, yaw deg/s, thrust u16); MIN_THRUST 1000 (below it the firmware sends 0 to the motors),
//    MAX_THRUST 60000 (the firmware clips there); `thrustLocked` starts true, is cleared by a setpoint with
//    thrust == 0 and set again when the commander's active priority is COMMANDER_PRIORITY_DISABLE.
//  - firmware src/modules/src/crtp_commander.c: port 3 channel 0 is RPYT; port 7 channel 0 the generic
//    setpoint [type][data], channel 1 the meta commands [cmd][data] with notifySetpointsStop = 0 and
//    `struct notifySetpointsStopPacket { uint32_t remainValidMillisecs; }`.
//  - firmware src/modules/src/crtp_commander_generic.c: enum packet_type stopType 0, positionType 7
//    (`struct positionPacket_s` <ffff> x, y, z m, yaw deg), velocityWorldType 8 (`struct velocityPacket_s`
//    <ffff> vx, vy, vz m/s, yawrate deg/s).
//  - cflib/crazyflie/commander.py `send_setpoint`: packs `<fffH` as (roll, -pitch, yawrate, thrust), i.e. it
//    negates pitch on the wire; thrust goes as given (cflib refuses values outside 0..0xFFFF).
//
// Pitch convention: RpytSetpoint::pitch_deg is in cflib's convention (the `pitch` argument of `send_setpoint`);
// the encoder writes -pitch_deg on the wire exactly as cflib does, so the firmware's attitude setpoint receives
// -pitch_deg. DecodeRpytSetpoint negates the wire value back, so decode(encode(s)) == s.

#include <cstdint>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp {

inline constexpr uint8_t kSetpointChannel = 0;           ///< port 3 and port 7: the setpoint itself
inline constexpr uint8_t kMetaCommandChannel = 1;        ///< port 7: meta commands
inline constexpr uint8_t kGenericTypeStop = 0;           ///< crtp_commander_generic.c stopType
inline constexpr uint8_t kGenericTypePosition = 7;       ///< positionType
inline constexpr uint8_t kGenericTypeVelocityWorld = 8;  ///< velocityWorldType
inline constexpr uint8_t kMetaNotifySetpointsStop = 0;   ///< crtp_commander.c metaNotifySetpointsStop
/// The firmware's thrust limits (crtp_commander_rpyt.c): below kMinThrust the motors get 0, above kMaxThrust
/// they are clipped. The encoder clamps to [0, kMaxThrust] and sends values below kMinThrust as given.
inline constexpr uint16_t kMinThrust = 1000;
inline constexpr uint16_t kMaxThrust = 60000;

/// Legacy attitude setpoint (port 3 channel 0, 14 payload bytes).
struct RpytSetpoint {
  float roll_deg = 0;
  float pitch_deg = 0;       ///< physical pitch (cflib's argument); the wire carries -pitch_deg
  float yaw_rate_dps = 0;
  uint16_t thrust = 0;       ///< motor command 0..60000 (unitless PWM scale; < 1000 means off in the firmware)
};

/// Position setpoint (port 7 channel 0, type 7): world frame.
struct PositionSetpoint {
  float x_m = 0, y_m = 0, z_m = 0;
  float yaw_deg = 0;
};

/// Velocity setpoint in the world frame (port 7 channel 0, type 8).
struct VelocityWorldSetpoint {
  float vx_mps = 0, vy_mps = 0, vz_mps = 0;
  float yaw_rate_dps = 0;
};

/// The stop setpoint (port 7 channel 0, type 0): no fields.
struct StopSetpoint {};

/// The notify-setpoint-stop meta command (port 7 channel 1, [0x00][u32]). The firmware ignores the value
/// today (crtp_commander.c: "an artifact of the old pull-based high-level commander") and only relaxes the
/// commander priority so that the high-level commander can take over.
struct NotifySetpointsStop {
  uint32_t remain_valid_ms = 0;
};

/// [0x3C] <fffH>(roll_deg, -pitch_deg, yaw_rate_dps, thrust) with thrust = round(clamp(thrust, 0, 60000)).
/// @param roll_deg, pitch_deg, yaw_rate_dps finite and within float range.
/// @param thrust finite; clamped to [0, 60000] and rounded to the nearest integer.
/// @throws std::invalid_argument if any value is non-finite (or a float out of binary32 range).
std::vector<uint8_t> EncodeRpytSetpoint(double roll_deg, double pitch_deg, double yaw_rate_dps, double thrust);
/// Encodes `setpoint` (thrust above 60000 clamped). @throws std::invalid_argument on a non-finite float.
std::vector<uint8_t> EncodeRpytSetpoint(const RpytSetpoint& setpoint);
/// Port 3 channel 0, exactly 14 payload bytes; pitch_deg is the negated wire value. Non-finite floats are
/// kInvalidField.
DecodeResult<RpytSetpoint> DecodeRpytSetpoint(ByteSpan bytes);

/// [0x7C][0x00]: motors off (stopType).
std::vector<uint8_t> EncodeStopSetpoint();
/// Port 7 channel 0, exactly [0x00].
DecodeResult<StopSetpoint> DecodeStopSetpoint(ByteSpan bytes);

/// [0x7C][0x07] <ffff>(x, y, z, yaw). @throws std::invalid_argument on a non-finite value.
std::vector<uint8_t> EncodePositionSetpoint(const PositionSetpoint& setpoint);
/// Port 7 channel 0, type 7, exactly 17 payload bytes; non-finite floats are kInvalidField.
DecodeResult<PositionSetpoint> DecodePositionSetpoint(ByteSpan bytes);

/// [0x7C][0x08] <ffff>(vx, vy, vz, yaw rate). @throws std::invalid_argument on a non-finite value.
std::vector<uint8_t> EncodeVelocityWorldSetpoint(const VelocityWorldSetpoint& setpoint);
/// Port 7 channel 0, type 8, exactly 17 payload bytes; non-finite floats are kInvalidField.
DecodeResult<VelocityWorldSetpoint> DecodeVelocityWorldSetpoint(ByteSpan bytes);

/// [0x7D][0x00] <I>(remain_valid_ms).
std::vector<uint8_t> EncodeNotifySetpointsStop(uint32_t remain_valid_ms);
/// Port 7 channel 1, type 0, exactly 5 payload bytes.
DecodeResult<NotifySetpointsStop> DecodeNotifySetpointsStop(ByteSpan bytes);

}  // namespace skyshield::crtp
