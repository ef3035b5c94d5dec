#pragma once

// Localization service packets (port 6): external position, external pose and the emergency stops.
//
// Sources relied on (Bitcraze):
//  - firmware src/modules/src/crtp_localization_service.c: enum locsrvChannels_t EXT_POSITION 0,
//    GENERIC_TYPE 1; extPositionHandler reads `struct CrtpExtPosition` from data[0]; genericLocHandle switches on
//    data[0] and extPoseHandler reads `struct CrtpExtPose` from data[1];
//  - firmware src/modules/interface/crtp_localization_service.h: struct CrtpExtPosition <fff> (x, y, z m),
//    struct CrtpExtPose <fffffff> (x, y, z m, qx, qy, qz, qw), enum locsrv_t EMERGENCY_STOP 3,
//    EMERGENCY_STOP_WATCHDOG 4, EXT_POSE 8. The firmware marks the two emergency stops deprecated in favour of
//    the supervisor port (9), which this file does not cover;
//  - cflib/crazyflie/localization.py: send_extpos packs '<fff', send_extpose packs '<Bfffffff' with EXT_POSE,
//    send_emergency_stop / send_emergency_stop_watchdog pack '<B' with the type alone.

#include <cstdint>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp {

inline constexpr uint8_t kLocalizationPositionChannel = 0;  ///< EXT_POSITION
inline constexpr uint8_t kLocalizationGenericChannel = 1;   ///< GENERIC_TYPE
inline constexpr uint8_t kLocalizationTypeEmergencyStop = 3;
inline constexpr uint8_t kLocalizationTypeEmergencyStopWatchdog = 4;
inline constexpr uint8_t kLocalizationTypeExternalPose = 8;

/// An external position measurement (motion capture), world frame.
struct ExternalPosition {
  float x_m = 0, y_m = 0, z_m = 0;
};

/// An external pose measurement: position (m) and attitude quaternion (x, y, z, w), world frame.
struct ExternalPose {
  float x_m = 0, y_m = 0, z_m = 0;
  float qx = 0, qy = 0, qz = 0, qw = 1;
};

/// [0x6C] <fff>(x, y, z). @throws std::invalid_argument on a non-finite value.
std::vector<uint8_t> EncodeExternalPosition(const ExternalPosition& position);
/// Port 6 channel 0, exactly 12 payload bytes; non-finite floats are kInvalidField.
DecodeResult<ExternalPosition> DecodeExternalPosition(ByteSpan bytes);

/// [0x6D][0x08] <fffffff>(x, y, z, qx, qy, qz, qw). The quaternion is sent as given (no normalization).
/// @throws std::invalid_argument on a non-finite value or an all-zero quaternion.
std::vector<uint8_t> EncodeExternalPose(const ExternalPose& pose);
/// Port 6 channel 1, type 8, exactly 29 payload bytes; non-finite floats are kInvalidField.
DecodeResult<ExternalPose> DecodeExternalPose(ByteSpan bytes);

/// [0x6D][0x03]: stop the motors now (deprecated in the firmware, still handled).
std::vector<uint8_t> EncodeEmergencyStop();
/// [0x6D][0x04]: arm the emergency-stop watchdog / feed it (deprecated in the firmware, still handled).
std::vector<uint8_t> EncodeEmergencyStopWatchdog();

/// Which emergency packet a port-6 channel-1 packet is.
enum class EmergencyStopKind : uint8_t { kStop = 3, kWatchdog = 4 };
/// Port 6 channel 1, exactly one payload byte, type 3 or 4.
DecodeResult<EmergencyStopKind> DecodeEmergencyStop(ByteSpan bytes);

}  // namespace skyshield::crtp
