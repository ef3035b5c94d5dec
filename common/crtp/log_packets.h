#pragma once

// Log service packets (port 5): the TOC (channel 0), block control (channel 1) and log data (channel 2), in
// the v2 protocol (16-bit variable ids).
//
// Sources relied on (Bitcraze):
//  - firmware src/modules/src/log.c: TOC_CH 0, CONTROL_CH 1, LOG_CH 2; CMD_GET_ITEM_V2 2, CMD_GET_INFO_V2 3;
//    CONTROL_DELETE_BLOCK 2, CONTROL_START_BLOCK 3 (period byte × 10 ms; 0 runs the block once),
//    CONTROL_STOP_BLOCK 4, CONTROL_RESET 5, CONTROL_CREATE_BLOCK_V2 6 (`struct ops_setting_v2 { uint8_t logType;
//    uint16_t id; }` packed, (size - 2) / 3 of them; id 0xFFFF would mean a raw memory address, not covered).
//    logTOCProcess: info reply [0x03][u16 count][u32 crc][u8 LOG_MAX_BLOCKS = 16][u8 LOG_MAX_OPS = 128] (9 bytes);
//    item reply [0x02][u16 id][u8 type][group NUL][name NUL], or the single byte [0x02] when the id is out of
//    range. logControlProcess answers every control command with [cmd][byte 1 of the request][status], status 0
//    or an errno (ENOENT 2, E2BIG 7, ENOEXEC 8, ENOMEM 12, EEXIST 17). logBlockTimed sends
//    [block id][u24 timestamp ms][values], at most LOG_MAX_LEN = 26 value bytes (logAppendBlockV2 refuses a
//    block whose values would exceed it with E2BIG). logGetType masks the TOC type with 0x0F.
//  - firmware src/modules/interface/log.h: LOG_UINT8 1, LOG_UINT16 2, LOG_UINT32 3, LOG_INT8 4, LOG_INT16 5,
//    LOG_INT32 6, LOG_FLOAT 7, LOG_FP16 8 (binary16, packed by single2half).
//  - cflib/crazyflie/log.py: the same command numbers; LogTocElement.types; the period byte is
//    int(period_in_ms / 10); the type byte of a TOC variable in create-block is fetch_as | stored_as << 4 (the
//    firmware keeps only the low nibble for TOC variables; this encoder sends the high nibble as 0).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "crtp/crtp_packet.h"
#include "crtp/decode_result.h"

namespace skyshield::crtp {

inline constexpr uint8_t kLogTocChannel = 0;
inline constexpr uint8_t kLogControlChannel = 1;
inline constexpr uint8_t kLogDataChannel = 2;
inline constexpr uint8_t kLogTocGetItemV2 = 0x02;
inline constexpr uint8_t kLogTocGetInfoV2 = 0x03;
/// The most value bytes in one log data packet (log.c LOG_MAX_LEN).
inline constexpr size_t kMaxLogValueBytes = 26;
/// The most variables one create-block packet carries: (30 - 2) / 3.
inline constexpr size_t kMaxLogBlockVariables = 9;
/// The id that means "raw memory address follows" in create block (not a TOC variable).
inline constexpr uint16_t kLogMemoryVariableId = 0xFFFF;
/// The largest u24 timestamp.
inline constexpr uint32_t kMaxLogTimestampMs = 0xFFFFFF;

/// Log variable types (log.h).
enum class LogVariableType : uint8_t {
  kUint8 = 1,
  kUint16 = 2,
  kUint32 = 3,
  kInt8 = 4,
  kInt16 = 5,
  kInt32 = 6,
  kFloat = 7,
  kFp16 = 8,
};

/// True for 1..8.
bool IsLogVariableType(uint8_t type);
/// Bytes on the wire: 1, 2, 4, 1, 2, 4, 4, 2. @throws std::invalid_argument for a value outside 1..8.
size_t LogVariableSize(LogVariableType type);

/// Block control commands (log.c CONTROL_*).
enum class LogControlCommand : uint8_t {
  kDeleteBlock = 0x02,
  kStartBlock = 0x03,
  kStopBlock = 0x04,
  kReset = 0x05,
  kCreateBlockV2 = 0x06,
};

/// Status bytes of a control reply (errno values of the firmware's newlib).
inline constexpr uint8_t kLogStatusOk = 0;
inline constexpr uint8_t kLogStatusNoEntry = 2;      ///< ENOENT: no such block or variable
inline constexpr uint8_t kLogStatusTooBig = 7;       ///< E2BIG: the block's values exceed 26 bytes
inline constexpr uint8_t kLogStatusNoExec = 8;       ///< ENOEXEC: unknown command
inline constexpr uint8_t kLogStatusNoMemory = 12;    ///< ENOMEM: no free block or operation
inline constexpr uint8_t kLogStatusExists = 17;      ///< EEXIST: the block id is taken

struct LogTocInfo {
  uint16_t variable_count = 0;
  uint32_t crc = 0;
  uint8_t max_blocks = 0;      ///< LOG_MAX_BLOCKS
  uint8_t max_operations = 0;  ///< LOG_MAX_OPS (variables over all blocks)
};

struct LogTocItem {
  uint16_t id = 0;
  LogVariableType type = LogVariableType::kUint8;
  std::string group;  ///< may be empty (a variable outside any group)
  std::string name;
};

struct LogBlockVariable {
  LogVariableType type = LogVariableType::kFloat;  ///< the type to send the value as
  uint16_t variable_id = 0;                        ///< TOC id, 0..0xFFFE
};

struct LogCreateBlock {
  uint8_t block_id = 0;
  std::vector<LogBlockVariable> variables;
};

struct LogStartBlock {
  uint8_t block_id = 0;
  uint32_t period_ms = 0;  ///< a multiple of 10 in 0..2550; 0 sends the block once
};

/// Stop or delete (the command names which).
struct LogBlockCommand {
  LogControlCommand command = LogControlCommand::kStopBlock;
  uint8_t block_id = 0;
};

/// The reply to any control command. For kReset, block_id echoes whatever byte 1 of the firmware's buffer held.
struct LogControlReply {
  LogControlCommand command = LogControlCommand::kReset;
  uint8_t block_id = 0;
  uint8_t status = kLogStatusOk;
};

/// The TOC info request and the reset command carry no fields.
struct LogTocInfoRequest {};
struct LogResetRequest {};

struct LogData {
  uint8_t block_id = 0;
  uint32_t timestamp_ms = 0;    ///< u24: the copter's tick count in ms, wrapping every 4.66 h
  std::vector<uint8_t> values;  ///< 0..26 bytes; unpack with DecodeLogValues (log_value_decoder.h)
};

// ---- TOC (channel 0) ----

/// [0x5C][0x03].
std::vector<uint8_t> EncodeLogTocInfoRequest();
/// Port 5 channel 0, exactly [0x03].
DecodeResult<LogTocInfoRequest> DecodeLogTocInfoRequest(ByteSpan bytes);
/// [0x5C][0x03][u16 count][u32 crc][u8 max blocks][u8 max ops] (the copter's reply; for tests and simulation).
std::vector<uint8_t> EncodeLogTocInfoReply(const LogTocInfo& info);
/// Port 5 channel 0, type 0x03, exactly 9 payload bytes.
DecodeResult<LogTocInfo> DecodeLogTocInfoReply(ByteSpan bytes);

/// [0x5C][0x02][u16 id].
std::vector<uint8_t> EncodeLogTocItemRequest(uint16_t id);
/// Port 5 channel 0, type 0x02, exactly 3 payload bytes; returns the id.
DecodeResult<uint16_t> DecodeLogTocItemRequest(ByteSpan bytes);
/// [0x5C][0x02][u16 id][u8 type][group NUL][name NUL].
/// @throws std::invalid_argument if the type is outside 1..8, a string contains NUL, the name is empty or the
///         packet would exceed 30 payload bytes (6 + group + name).
std::vector<uint8_t> EncodeLogTocItemReply(const LogTocItem& item);
/// Port 5 channel 0, type 0x02. Errors: the one-byte "id out of range" reply (kTooShort), a type outside 1..8,
/// a missing NUL or an empty name (kInvalidField), bytes after the name's NUL (kTooLong).
DecodeResult<LogTocItem> DecodeLogTocItemReply(ByteSpan bytes);

// ---- Control (channel 1) ----

/// [0x5D][0x06][block id] + n × [type][u16 variable id].
/// @throws std::invalid_argument for no variables, more than 9, a type outside 1..8, variable id 0xFFFF or
///         value bytes over 26 (the firmware's E2BIG).
std::vector<uint8_t> EncodeLogCreateBlock(const LogCreateBlock& block);
/// Port 5 channel 1, type 0x06, 2 + 3n payload bytes with 1 <= n <= 9; types 1..8 (low nibble; the high
/// nibble is ignored as the firmware does), ids other than 0xFFFF, at most 26 value bytes.
DecodeResult<LogCreateBlock> DecodeLogCreateBlock(ByteSpan bytes);

/// [0x5D][0x03][block id][period_ms / 10].
/// @throws std::invalid_argument unless period_ms is a multiple of 10 in 0..2550.
std::vector<uint8_t> EncodeLogStartBlock(const LogStartBlock& start);
/// Port 5 channel 1, type 0x03, exactly 3 payload bytes.
DecodeResult<LogStartBlock> DecodeLogStartBlock(ByteSpan bytes);

/// [0x5D][cmd][block id] for kStopBlock or kDeleteBlock.
/// @throws std::invalid_argument for any other command.
std::vector<uint8_t> EncodeLogBlockCommand(const LogBlockCommand& command);
/// Port 5 channel 1, type `expected` (kStopBlock or kDeleteBlock), exactly 2 payload bytes.
DecodeResult<LogBlockCommand> DecodeLogBlockCommand(ByteSpan bytes, LogControlCommand expected);

/// [0x5D][0x05]: delete every block.
std::vector<uint8_t> EncodeLogReset();
/// Port 5 channel 1, exactly [0x05].
DecodeResult<LogResetRequest> DecodeLogReset(ByteSpan bytes);

/// [0x5D][cmd][block id][status] (the copter's reply; for tests and simulation).
std::vector<uint8_t> EncodeLogControlReply(const LogControlReply& reply);
/// Port 5 channel 1, exactly 3 payload bytes, command one of 2..6.
DecodeResult<LogControlReply> DecodeLogControlReply(ByteSpan bytes);

// ---- Data (channel 2) ----

/// [0x5E][block id][u24 timestamp ms][values] (the copter's packet; for tests and simulation).
/// @throws std::invalid_argument if timestamp_ms > 0xFFFFFF or values exceed 26 bytes.
std::vector<uint8_t> EncodeLogData(const LogData& data);
/// Port 5 channel 2, at least 4 payload bytes (at most 26 value bytes follows from the CRTP limit).
DecodeResult<LogData> DecodeLogData(ByteSpan bytes);

}  // namespace skyshield::crtp
