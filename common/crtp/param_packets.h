#pragma once

// Parameter service packets (port 2), v2 protocol (16-bit ids): TOC (channel 0), read (channel 1) and write
// (channel 2).
//
// Sources relied on (Bitcraze):
//  - firmware src/modules/src/param_task.c and cflib/crazyflie/param.py: TOC_CH 0, READ_CH 1, WRITE_CH 2,
//    MISC_CH 3 (not covered);
//  - firmware src/modules/src/param_logic.c: CMD_GET_ITEM_V2 2, CMD_GET_INFO_V2 3. paramTOCProcess: info reply
//    [0x03][u16 count][u32 crc] (7 bytes, no block limits unlike the log TOC); item reply [0x02][u16 id]
//    [u8 type][group NUL][name NUL], or [0x02] alone when the id is out of range. paramReadProcess: request
//    [u16 id]; reply [u16 id][0][value] or [u16 id][ENOENT = 2] (3 bytes) for an unknown id.
//    paramWriteProcess: request [u16 id][value]; the reply echoes the request, or is [u16 id][PARAM_NOT_FOUND = 2]
//    (3 bytes) for an unknown id; a read-only parameter gets no reply at all;
//  - firmware src/modules/interface/param.h: the type byte: bits 0-1 size (1, 2, 4, 8 bytes), bit 2 float,
//    bit 3 unsigned, bit 4 PARAM_EXTENDED, bit 5 PARAM_CORE, bit 6 PARAM_RONLY, bit 7 PARAM_GROUP;
//  - cflib/crazyflie/param.py ParamTocElement.types: the low nibble 0x00 int8, 0x01 int16, 0x02 int32,
//    0x03 int64, 0x05 FP16, 0x06 float, 0x07 double, 0x08 uint8, 0x09 uint16, 0x0A uint32, 0x0B uint64.
//
// Values travel as doubles: exact for every type except int64/uint64 beyond 2^53 (the encoder refuses those,
// the decoder rounds them to the nearest double).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp {

inline constexpr uint8_t kParamTocChannel = 0;
inline constexpr uint8_t kParamReadChannel = 1;
inline constexpr uint8_t kParamWriteChannel = 2;
inline constexpr uint8_t kParamTocGetItemV2 = 0x02;
inline constexpr uint8_t kParamTocGetInfoV2 = 0x03;
/// Status of a read reply: 0 or ENOENT; of a write reply to an unknown id: PARAM_NOT_FOUND (also 2).
inline constexpr uint8_t kParamStatusOk = 0;
inline constexpr uint8_t kParamStatusNotFound = 2;

/// The low nibble of the param type byte.
enum class ParamValueType : uint8_t {
  kInt8 = 0x00,
  kInt16 = 0x01,
  kInt32 = 0x02,
  kInt64 = 0x03,
  kFp16 = 0x05,
  kFloat = 0x06,
  kDouble = 0x07,
  kUint8 = 0x08,
  kUint16 = 0x09,
  kUint32 = 0x0A,
  kUint64 = 0x0B,
};

/// True for the eleven values above (0x04 and 0x0C..0x0F are not types).
bool IsParamValueType(uint8_t type);
/// 1, 2, 4 or 8 bytes. @throws std::invalid_argument for a value that is not a type.
size_t ParamValueSize(ParamValueType type);

struct ParamTocInfo {
  uint16_t parameter_count = 0;
  uint32_t crc = 0;
};

struct ParamTocItem {
  uint16_t id = 0;
  ParamValueType type = ParamValueType::kUint8;
  bool read_only = false;  ///< PARAM_RONLY
  bool core = false;       ///< PARAM_CORE
  bool extended = false;   ///< PARAM_EXTENDED (extended type readable on the misc channel)
  std::string group;
  std::string name;
};

struct ParamReadReply {
  uint16_t id = 0;
  uint8_t status = kParamStatusOk;  ///< kParamStatusOk, or an errno with no value (ENOENT: unknown id)
  double value = 0;                 ///< the value when status == 0
};

struct ParamWrite {
  uint16_t id = 0;
  double value = 0;
};

struct ParamWriteReply {
  uint16_t id = 0;
  bool found = true;  ///< false for the 3-byte [id][PARAM_NOT_FOUND] reply (see DecodeParamWriteReply)
  double value = 0;   ///< the value the copter echoed when found
};

// ---- TOC (channel 0) ----

/// [0x2C][0x03].
std::vector<uint8_t> EncodeParamTocInfoRequest();
/// [0x2C][0x03][u16 count][u32 crc] (the copter's reply; for tests and simulation).
std::vector<uint8_t> EncodeParamTocInfoReply(const ParamTocInfo& info);
/// Port 2 channel 0, type 0x03, exactly 7 payload bytes.
DecodeResult<ParamTocInfo> DecodeParamTocInfoReply(ByteSpan bytes);

/// [0x2C][0x02][u16 id].
std::vector<uint8_t> EncodeParamTocItemRequest(uint16_t id);
/// Port 2 channel 0, type 0x02, exactly 3 payload bytes; returns the id.
DecodeResult<uint16_t> DecodeParamTocItemRequest(ByteSpan bytes);
/// [0x2C][0x02][u16 id][u8 type byte][group NUL][name NUL].
/// @throws std::invalid_argument for an invalid type, a NUL inside a string, an empty name or more than 30
///         payload bytes.
std::vector<uint8_t> EncodeParamTocItemReply(const ParamTocItem& item);
/// Port 2 channel 0, type 0x02. Errors: the one-byte "id out of range" reply (kTooShort), a low nibble that is
/// not a type or the group bit set (kInvalidField), the name errors of the log TOC.
DecodeResult<ParamTocItem> DecodeParamTocItemReply(ByteSpan bytes);

// ---- Read (channel 1) ----

/// [0x2D][u16 id].
std::vector<uint8_t> EncodeParamReadRequest(uint16_t id);
/// Port 2 channel 1, exactly 2 payload bytes; returns the id.
DecodeResult<uint16_t> DecodeParamReadRequest(ByteSpan bytes);
/// [0x2D][u16 id][0][value as `type`] (the copter's reply; for tests and simulation).
/// @throws std::invalid_argument as EncodeParamValue.
std::vector<uint8_t> EncodeParamReadReply(uint16_t id, ParamValueType type, double value);
/// Port 2 channel 1: [u16 id][0][value of ParamValueSize(type) bytes], or [u16 id][status != 0].
/// A non-finite float value is kInvalidField.
DecodeResult<ParamReadReply> DecodeParamReadReply(ByteSpan bytes, ParamValueType type);

// ---- Write (channel 2) ----

/// [0x2E][u16 id][value as `type`].
/// @throws std::invalid_argument as EncodeParamValue.
std::vector<uint8_t> EncodeParamWrite(uint16_t id, ParamValueType type, double value);
/// Port 2 channel 2, exactly 2 + ParamValueSize(type) payload bytes.
DecodeResult<ParamWrite> DecodeParamWrite(ByteSpan bytes, ParamValueType type);
/// Port 2 channel 2: the echo [u16 id][value], or [u16 id][2] (found = false) for an unknown id. For 1-byte
/// types the two have the same size and the decoder reports found = true with the byte as the value; compare
/// it with the value written (cflib has the same ambiguity).
DecodeResult<ParamWriteReply> DecodeParamWriteReply(ByteSpan bytes, ParamValueType type);

// ---- Values ----

/// `value` as `type`, little-endian.
/// @throws std::invalid_argument if `type` is not a type, the value is non-finite, an integer value is not an
///         integer, is outside its type's range or (64-bit types) beyond ±2^53, or a float value exceeds its format
///         (binary32 for float, ±65504 for FP16).
std::vector<uint8_t> EncodeParamValue(ParamValueType type, double value);
/// Reads ParamValueSize(type) bytes at `bytes` (the caller has checked the length); false for a non-finite
/// float.
bool DecodeParamValue(ParamValueType type, const uint8_t* bytes, double* value);

}  // namespace skyshield::crtp
