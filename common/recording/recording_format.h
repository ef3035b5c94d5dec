#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "recording/proto/recording.pb.h"

// The recording format of `skyshield record` (schema and framing: recording/proto/recording.proto). This
// library knows nothing of DDS: a sample is a topic name, a type name, a receive time and opaque CDR bytes;
// common/dds/recording_codec.h turns those bytes into loop samples and back.

namespace skyshield::recording {

/// RecordingHeader.magic of every recording.
inline constexpr const char* kRecordingMagic = "skyshield.recording";
/// The format version this build writes and reads (RecordingHeader.format_version).
inline constexpr uint32_t kRecordingFormatVersion = 1;
/// Largest record a reader accepts. The largest sample the topics allow (a `world` at loop::SampleLimits'
/// 256 obstacles of 64 vertices) is about 270 kB, so a larger length prefix can only be damage.
inline constexpr uint32_t kMaxRecordBytes = 64u << 20;

/// A recording that cannot be created, written or read: I/O failure, not a recording, wrong version.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// CRC-32 with the IEEE 802.3 polynomial (reflected 0xEDB88320, initial and final XOR 0xFFFFFFFF), the
/// checksum of zlib's crc32 and of PNG: Crc32("123456789") == 0xCBF43926. Chain calls by passing the
/// previous result as `crc`.
uint32_t Crc32(std::string_view bytes, uint32_t crc = 0);

/// RecordedSample.crc32 as defined in recording.proto: CRC-32 over topic, 0x00, type_name, 0x00,
/// receive_time_ns (8 bytes little-endian), cdr. The sample's own crc32 field is not read.
uint32_t RecordedSampleCrc32(const proto::RecordedSample& sample);

/// A RecordedSample with its checksum filled in.
proto::RecordedSample MakeRecordedSample(std::string topic, std::string type_name, int64_t receive_time_ns,
                                         std::string cdr);

/// "learned", "restrictive", "fixed_box", "learned_calibrated"; "unspecified" for SHIELD_MODE_UNSPECIFIED or a value outside the enum.
const char* ShieldModeName(proto::ShieldMode mode);
/// Inverse of ShieldModeName for "learned", "restrictive", "fixed_box" and "learned_calibrated".
/// @throws std::invalid_argument for any other name (the name is in the message).
proto::ShieldMode ShieldModeFromName(const std::string& name);

}  // namespace skyshield::recording
