#include "crtp/log_packets.h"

#include <stdexcept>
#include <string>

#include "crtp/little_endian.h"
#include "crtp/toc_strings.h"

namespace skyshield::crtp {
namespace {

constexpr size_t kTocInfoReplySize = 9;  // [0x03][u16][u32][u8][u8]
constexpr size_t kTocItemRequestSize = 3;
constexpr size_t kTocItemFixedSize = 4;  // [0x02][u16 id][u8 type], then the names
constexpr size_t kCreateBlockFixedSize = 2;
constexpr size_t kBlockVariableSize = 3;
constexpr size_t kLogDataHeaderSize = 4;  // [block id][u24 timestamp]
constexpr uint32_t kPeriodUnitMs = 10;

DecodeError Invalid(const char* what, const std::string& why) {
  return DecodeError{DecodeErrorCode::kInvalidField, std::string(what) + ": " + why};
}

bool IsControlCommand(uint8_t command) { return command >= 0x02 && command <= 0x06; }

}  // namespace

bool IsLogVariableType(uint8_t type) { return type >= 1 && type <= 8; }

size_t LogVariableSize(LogVariableType type) {
  switch (type) {
    case LogVariableType::kUint8:
    case LogVariableType::kInt8: return 1;
    case LogVariableType::kUint16:
    case LogVariableType::kInt16:
    case LogVariableType::kFp16: return 2;
    case LogVariableType::kUint32:
    case LogVariableType::kInt32:
    case LogVariableType::kFloat: return 4;
  }
  throw std::invalid_argument("log variable type must be 1..8, got " + std::to_string(static_cast<int>(type)));
}

// ---- TOC ----

std::vector<uint8_t> EncodeLogTocInfoRequest() {
  return EncodePacket(Port::kLog, kLogTocChannel, std::vector<uint8_t>{kLogTocGetInfoV2});
}

DecodeResult<LogTocInfoRequest> DecodeLogTocInfoRequest(ByteSpan bytes) {
  constexpr const char* kWhat = "log TOC info request";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), kLogTocGetInfoV2, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), 1, kWhat, &error)) {
    return error;
  }
  return LogTocInfoRequest{};
}

std::vector<uint8_t> EncodeLogTocInfoReply(const LogTocInfo& info) {
  std::vector<uint8_t> payload{kLogTocGetInfoV2};
  AppendU16Le(payload, info.variable_count);
  AppendU32Le(payload, info.crc);
  AppendU8(payload, info.max_blocks);
  AppendU8(payload, info.max_operations);
  return EncodePacket(Port::kLog, kLogTocChannel, payload);
}

DecodeResult<LogTocInfo> DecodeLogTocInfoReply(ByteSpan bytes) {
  constexpr const char* kWhat = "log TOC info reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kLogTocGetInfoV2, kWhat, &error) || !CheckPayloadSize(p, kTocInfoReplySize, kWhat, &error)) {
    return error;
  }
  return LogTocInfo{LoadU16Le(p.data + 1), LoadU32Le(p.data + 3), p.data[7], p.data[8]};
}

std::vector<uint8_t> EncodeLogTocItemRequest(uint16_t id) {
  std::vector<uint8_t> payload{kLogTocGetItemV2};
  AppendU16Le(payload, id);
  return EncodePacket(Port::kLog, kLogTocChannel, payload);
}

DecodeResult<uint16_t> DecodeLogTocItemRequest(ByteSpan bytes) {
  constexpr const char* kWhat = "log TOC item request";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), kLogTocGetItemV2, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), kTocItemRequestSize, kWhat, &error)) {
    return error;
  }
  return LoadU16Le(payload.value().data + 1);
}

std::vector<uint8_t> EncodeLogTocItemReply(const LogTocItem& item) {
  if (!IsLogVariableType(static_cast<uint8_t>(item.type))) {
    throw std::invalid_argument("log TOC item type must be 1..8, got " + std::to_string(static_cast<int>(item.type)));
  }
  std::vector<uint8_t> payload{kLogTocGetItemV2};
  AppendU16Le(payload, item.id);
  AppendU8(payload, static_cast<uint8_t>(item.type));
  AppendTocNames(payload, item.group, item.name);
  if (payload.size() > kMaxPayloadSize) {
    throw std::invalid_argument("log TOC item '" + item.group + "." + item.name + "' needs " +
                                std::to_string(payload.size()) + " payload bytes, at most 30");
  }
  return EncodePacket(Port::kLog, kLogTocChannel, payload);
}

DecodeResult<LogTocItem> DecodeLogTocItemReply(ByteSpan bytes) {
  constexpr const char* kWhat = "log TOC item reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kLogTocGetItemV2, kWhat, &error)) return error;
  if (p.size == 1) return DecodeError{DecodeErrorCode::kTooShort, "log TOC item reply: id out of range (1-byte reply)"};
  if (!CheckPayloadMinimum(p, kTocItemFixedSize, kWhat, &error)) return error;
  LogTocItem item;
  item.id = LoadU16Le(p.data + 1);
  if (!IsLogVariableType(p.data[3])) return Invalid(kWhat, "variable type " + std::to_string(p.data[3]));
  item.type = static_cast<LogVariableType>(p.data[3]);
  if (!ParseTocNames(p.Sub(kTocItemFixedSize, p.size - kTocItemFixedSize), kWhat, &item.group, &item.name, &error)) {
    return error;
  }
  return item;
}

// ---- Control ----

std::vector<uint8_t> EncodeLogCreateBlock(const LogCreateBlock& block) {
  const size_t n = block.variables.size();
  if (n == 0) throw std::invalid_argument("log block " + std::to_string(block.block_id) + " has no variables");
  if (n > kMaxLogBlockVariables) {
    throw std::invalid_argument("log block " + std::to_string(block.block_id) + " has " + std::to_string(n) +
                                " variables, at most 9 fit in one create-block packet");
  }
  std::vector<uint8_t> payload{static_cast<uint8_t>(LogControlCommand::kCreateBlockV2), block.block_id};
  size_t value_bytes = 0;
  for (const LogBlockVariable& variable : block.variables) {
    const auto type = static_cast<uint8_t>(variable.type);
    if (!IsLogVariableType(type)) {
      throw std::invalid_argument("log block variable type must be 1..8, got " + std::to_string(type));
    }
    if (variable.variable_id == kLogMemoryVariableId) {
      throw std::invalid_argument("log variable id 0xFFFF is reserved for memory variables");
    }
    value_bytes += LogVariableSize(variable.type);
    AppendU8(payload, type);
    AppendU16Le(payload, variable.variable_id);
  }
  if (value_bytes > kMaxLogValueBytes) {
    throw std::invalid_argument("log block " + std::to_string(block.block_id) + " needs " +
                                std::to_string(value_bytes) + " value bytes, at most 26 (firmware LOG_MAX_LEN)");
  }
  return EncodePacket(Port::kLog, kLogControlChannel, payload);
}

DecodeResult<LogCreateBlock> DecodeLogCreateBlock(ByteSpan bytes) {
  constexpr const char* kWhat = "log create block";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogControlChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, static_cast<uint8_t>(LogControlCommand::kCreateBlockV2), kWhat, &error) ||
      !CheckPayloadMinimum(p, kCreateBlockFixedSize + kBlockVariableSize, kWhat, &error)) {
    return error;
  }
  const size_t entry_bytes = p.size - kCreateBlockFixedSize;
  if (entry_bytes % kBlockVariableSize != 0) {
    return DecodeError{DecodeErrorCode::kTooShort, std::string(kWhat) + ": " + std::to_string(entry_bytes) +
                                                       " variable bytes, not a multiple of 3"};
  }
  LogCreateBlock block;
  block.block_id = p.data[1];
  size_t value_bytes = 0;
  for (size_t offset = kCreateBlockFixedSize; offset < p.size; offset += kBlockVariableSize) {
    const uint8_t type = p.data[offset] & 0x0F;  // log.c: settings[i].logType & LOG_TYPE_MASK
    if (!IsLogVariableType(type)) return Invalid(kWhat, "variable type " + std::to_string(type));
    const uint16_t id = LoadU16Le(p.data + offset + 1);
    if (id == kLogMemoryVariableId) return Invalid(kWhat, "memory variable (id 0xFFFF) not supported");
    block.variables.push_back(LogBlockVariable{static_cast<LogVariableType>(type), id});
    value_bytes += LogVariableSize(static_cast<LogVariableType>(type));
  }
  if (value_bytes > kMaxLogValueBytes) {
    return Invalid(kWhat, std::to_string(value_bytes) + " value bytes, at most 26");
  }
  return block;
}

std::vector<uint8_t> EncodeLogStartBlock(const LogStartBlock& start) {
  if (start.period_ms % kPeriodUnitMs != 0 || start.period_ms > 255 * kPeriodUnitMs) {
    throw std::invalid_argument("log block period must be a multiple of 10 ms in 0..2550, got " +
                                std::to_string(start.period_ms));
  }
  return EncodePacket(Port::kLog, kLogControlChannel,
                      std::vector<uint8_t>{static_cast<uint8_t>(LogControlCommand::kStartBlock), start.block_id,
                                           static_cast<uint8_t>(start.period_ms / kPeriodUnitMs)});
}

DecodeResult<LogStartBlock> DecodeLogStartBlock(ByteSpan bytes) {
  constexpr const char* kWhat = "log start block";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogControlChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, static_cast<uint8_t>(LogControlCommand::kStartBlock), kWhat, &error) ||
      !CheckPayloadSize(p, 3, kWhat, &error)) {
    return error;
  }
  return LogStartBlock{p.data[1], static_cast<uint32_t>(p.data[2]) * kPeriodUnitMs};
}

std::vector<uint8_t> EncodeLogBlockCommand(const LogBlockCommand& command) {
  if (command.command != LogControlCommand::kStopBlock && command.command != LogControlCommand::kDeleteBlock) {
    throw std::invalid_argument("log block command must be stop (4) or delete (2), got " +
                                std::to_string(static_cast<int>(command.command)));
  }
  return EncodePacket(Port::kLog, kLogControlChannel,
                      std::vector<uint8_t>{static_cast<uint8_t>(command.command), command.block_id});
}

DecodeResult<LogBlockCommand> DecodeLogBlockCommand(ByteSpan bytes, LogControlCommand expected) {
  constexpr const char* kWhat = "log block command";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogControlChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, static_cast<uint8_t>(expected), kWhat, &error) || !CheckPayloadSize(p, 2, kWhat, &error)) {
    return error;
  }
  return LogBlockCommand{expected, p.data[1]};
}

std::vector<uint8_t> EncodeLogReset() {
  return EncodePacket(Port::kLog, kLogControlChannel,
                      std::vector<uint8_t>{static_cast<uint8_t>(LogControlCommand::kReset)});
}

DecodeResult<LogResetRequest> DecodeLogReset(ByteSpan bytes) {
  constexpr const char* kWhat = "log reset";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogControlChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), static_cast<uint8_t>(LogControlCommand::kReset), kWhat, &error) ||
      !CheckPayloadSize(payload.value(), 1, kWhat, &error)) {
    return error;
  }
  return LogResetRequest{};
}

std::vector<uint8_t> EncodeLogControlReply(const LogControlReply& reply) {
  const auto command = static_cast<uint8_t>(reply.command);
  if (!IsControlCommand(command)) {
    throw std::invalid_argument("log control command must be 2..6, got " + std::to_string(command));
  }
  return EncodePacket(Port::kLog, kLogControlChannel, std::vector<uint8_t>{command, reply.block_id, reply.status});
}

DecodeResult<LogControlReply> DecodeLogControlReply(ByteSpan bytes) {
  constexpr const char* kWhat = "log control reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogControlChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadMinimum(p, 1, kWhat, &error)) return error;
  if (!IsControlCommand(p.data[0])) {
    return DecodeError{DecodeErrorCode::kWrongType, std::string(kWhat) + ": command " + std::to_string(p.data[0])};
  }
  if (!CheckPayloadSize(p, 3, kWhat, &error)) return error;
  return LogControlReply{static_cast<LogControlCommand>(p.data[0]), p.data[1], p.data[2]};
}

// ---- Data ----

std::vector<uint8_t> EncodeLogData(const LogData& data) {
  if (data.timestamp_ms > kMaxLogTimestampMs) {
    throw std::invalid_argument("log timestamp must fit 24 bits, got " + std::to_string(data.timestamp_ms));
  }
  if (data.values.size() > kMaxLogValueBytes) {
    throw std::invalid_argument("log data has " + std::to_string(data.values.size()) + " value bytes, at most 26");
  }
  std::vector<uint8_t> payload;
  payload.reserve(kLogDataHeaderSize + data.values.size());
  AppendU8(payload, data.block_id);
  for (int shift = 0; shift < 24; shift += 8) AppendU8(payload, static_cast<uint8_t>((data.timestamp_ms >> shift) & 0xFF));
  for (uint8_t byte : data.values) AppendU8(payload, byte);
  return EncodePacket(Port::kLog, kLogDataChannel, payload);
}

DecodeResult<LogData> DecodeLogData(ByteSpan bytes) {
  constexpr const char* kWhat = "log data";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kLog, kLogDataChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadMinimum(p, kLogDataHeaderSize, kWhat, &error)) return error;
  LogData data;
  data.block_id = p.data[0];
  data.timestamp_ms = LoadU24Le(p.data + 1);
  data.values.assign(p.data + kLogDataHeaderSize, p.data + p.size);
  return data;
}

}  // namespace skyshield::crtp
