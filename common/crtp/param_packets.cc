#include "crtp/param_packets.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "crtp/encode_checks.h"
#include "crtp/half_float.h"
#include "crtp/little_endian.h"
#include "crtp/toc_strings.h"

namespace skyshield::crtp {
namespace {

constexpr size_t kTocInfoReplySize = 7;  // [0x03][u16][u32]
constexpr size_t kTocItemFixedSize = 4;  // [0x02][u16 id][u8 type]
constexpr size_t kIdSize = 2;
constexpr size_t kReadReplyFixedSize = 3;  // [u16 id][status]
constexpr uint8_t kTypeNibble = 0x0F;
constexpr uint8_t kExtendedBit = 1 << 4;
constexpr uint8_t kCoreBit = 1 << 5;
constexpr uint8_t kReadOnlyBit = 1 << 6;
constexpr uint8_t kGroupBit = 1 << 7;
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

DecodeError Invalid(const char* what, const std::string& why) {
  return DecodeError{DecodeErrorCode::kInvalidField, std::string(what) + ": " + why};
}

/// [minimum, maximum] of an integer param type (64-bit types limited to the exact doubles).
void IntegerRange(ParamValueType type, double* minimum, double* maximum) {
  switch (type) {
    case ParamValueType::kInt8: *minimum = -128; *maximum = 127; return;
    case ParamValueType::kInt16: *minimum = -32768; *maximum = 32767; return;
    case ParamValueType::kInt32: *minimum = -2147483648.0; *maximum = 2147483647.0; return;
    case ParamValueType::kInt64: *minimum = -kMaxExactInteger; *maximum = kMaxExactInteger; return;
    case ParamValueType::kUint8: *minimum = 0; *maximum = 255; return;
    case ParamValueType::kUint16: *minimum = 0; *maximum = 65535; return;
    case ParamValueType::kUint32: *minimum = 0; *maximum = 4294967295.0; return;
    case ParamValueType::kUint64: *minimum = 0; *maximum = kMaxExactInteger; return;
    default: break;
  }
  throw std::invalid_argument("not an integer param type");
}

}  // namespace

bool IsParamValueType(uint8_t type) { return type <= 0x0B && type != 0x04; }

size_t ParamValueSize(ParamValueType type) {
  const auto bits = static_cast<uint8_t>(type);
  if (!IsParamValueType(bits)) {
    throw std::invalid_argument("param type must be one of 0x00-0x03, 0x05-0x0B, got " + std::to_string(bits));
  }
  return size_t{1} << (bits & 0x03);  // param.h PARAM_BYTES_MASK: 1, 2, 4, 8 bytes
}

std::vector<uint8_t> EncodeParamValue(ParamValueType type, double value) {
  const size_t size = ParamValueSize(type);
  RequireFinite(value, "param value");
  std::vector<uint8_t> out;
  out.reserve(size);
  switch (type) {
    case ParamValueType::kFp16:
      if (std::fabs(value) > 65504.0) {
        throw std::invalid_argument("param FP16 value must be within ±65504, got " + std::to_string(value));
      }
      AppendU16Le(out, FloatToHalf(static_cast<float>(value)));
      return out;
    case ParamValueType::kFloat: AppendF32Le(out, RequireFiniteFloat(value, "param float value")); return out;
    case ParamValueType::kDouble: AppendF64Le(out, value); return out;
    default: break;
  }
  double minimum = 0, maximum = 0;
  IntegerRange(type, &minimum, &maximum);
  if (value != std::floor(value) || value < minimum || value > maximum) {
    throw std::invalid_argument("param value " + std::to_string(value) + " does not fit param type " +
                                std::to_string(static_cast<int>(type)));
  }
  const auto bits = static_cast<uint64_t>(static_cast<int64_t>(value));  // two's complement for negatives
  switch (size) {
    case 1: AppendU8(out, static_cast<uint8_t>(bits & 0xFF)); break;
    case 2: AppendU16Le(out, static_cast<uint16_t>(bits & 0xFFFF)); break;
    case 4: AppendU32Le(out, static_cast<uint32_t>(bits & 0xFFFFFFFF)); break;
    default: AppendU64Le(out, bits); break;
  }
  return out;
}

bool DecodeParamValue(ParamValueType type, const uint8_t* bytes, double* value) {
  switch (type) {
    case ParamValueType::kInt8: *value = static_cast<int8_t>(bytes[0]); return true;
    case ParamValueType::kInt16: *value = static_cast<int16_t>(LoadU16Le(bytes)); return true;
    case ParamValueType::kInt32: *value = static_cast<int32_t>(LoadU32Le(bytes)); return true;
    case ParamValueType::kInt64: *value = static_cast<double>(static_cast<int64_t>(LoadU64Le(bytes))); return true;
    case ParamValueType::kUint8: *value = bytes[0]; return true;
    case ParamValueType::kUint16: *value = LoadU16Le(bytes); return true;
    case ParamValueType::kUint32: *value = LoadU32Le(bytes); return true;
    case ParamValueType::kUint64: *value = static_cast<double>(LoadU64Le(bytes)); return true;
    case ParamValueType::kFp16: *value = HalfToFloat(LoadU16Le(bytes)); break;
    case ParamValueType::kFloat: *value = LoadF32Le(bytes); break;
    case ParamValueType::kDouble: *value = LoadF64Le(bytes); break;
  }
  return std::isfinite(*value);
}

// ---- TOC ----

std::vector<uint8_t> EncodeParamTocInfoRequest() {
  return EncodePacket(Port::kParam, kParamTocChannel, std::vector<uint8_t>{kParamTocGetInfoV2});
}

std::vector<uint8_t> EncodeParamTocInfoReply(const ParamTocInfo& info) {
  std::vector<uint8_t> payload{kParamTocGetInfoV2};
  AppendU16Le(payload, info.parameter_count);
  AppendU32Le(payload, info.crc);
  return EncodePacket(Port::kParam, kParamTocChannel, payload);
}

DecodeResult<ParamTocInfo> DecodeParamTocInfoReply(ByteSpan bytes) {
  constexpr const char* kWhat = "param TOC info reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kParamTocGetInfoV2, kWhat, &error) || !CheckPayloadSize(p, kTocInfoReplySize, kWhat, &error)) {
    return error;
  }
  return ParamTocInfo{LoadU16Le(p.data + 1), LoadU32Le(p.data + 3)};
}

std::vector<uint8_t> EncodeParamTocItemRequest(uint16_t id) {
  std::vector<uint8_t> payload{kParamTocGetItemV2};
  AppendU16Le(payload, id);
  return EncodePacket(Port::kParam, kParamTocChannel, payload);
}

DecodeResult<uint16_t> DecodeParamTocItemRequest(ByteSpan bytes) {
  constexpr const char* kWhat = "param TOC item request";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckTypeByte(payload.value(), kParamTocGetItemV2, kWhat, &error) ||
      !CheckPayloadSize(payload.value(), 3, kWhat, &error)) {
    return error;
  }
  return LoadU16Le(payload.value().data + 1);
}

std::vector<uint8_t> EncodeParamTocItemReply(const ParamTocItem& item) {
  const auto type = static_cast<uint8_t>(item.type);
  if (!IsParamValueType(type)) throw std::invalid_argument("param TOC item type " + std::to_string(type));
  uint8_t type_byte = type;
  if (item.extended) type_byte |= kExtendedBit;
  if (item.core) type_byte |= kCoreBit;
  if (item.read_only) type_byte |= kReadOnlyBit;
  std::vector<uint8_t> payload{kParamTocGetItemV2};
  AppendU16Le(payload, item.id);
  AppendU8(payload, type_byte);
  AppendTocNames(payload, item.group, item.name);
  if (payload.size() > kMaxPayloadSize) {
    throw std::invalid_argument("param TOC item '" + item.group + "." + item.name + "' needs " +
                                std::to_string(payload.size()) + " payload bytes, at most 30");
  }
  return EncodePacket(Port::kParam, kParamTocChannel, payload);
}

DecodeResult<ParamTocItem> DecodeParamTocItemReply(ByteSpan bytes) {
  constexpr const char* kWhat = "param TOC item reply";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamTocChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckTypeByte(p, kParamTocGetItemV2, kWhat, &error)) return error;
  if (p.size == 1) {
    return DecodeError{DecodeErrorCode::kTooShort, "param TOC item reply: id out of range (1-byte reply)"};
  }
  if (!CheckPayloadMinimum(p, kTocItemFixedSize, kWhat, &error)) return error;
  const uint8_t type_byte = p.data[3];
  if ((type_byte & kGroupBit) != 0) return Invalid(kWhat, "group bit set in a variable's type byte");
  if (!IsParamValueType(type_byte & kTypeNibble)) {
    return Invalid(kWhat, "value type " + std::to_string(type_byte & kTypeNibble));
  }
  ParamTocItem item;
  item.id = LoadU16Le(p.data + 1);
  item.type = static_cast<ParamValueType>(type_byte & kTypeNibble);
  item.extended = (type_byte & kExtendedBit) != 0;
  item.core = (type_byte & kCoreBit) != 0;
  item.read_only = (type_byte & kReadOnlyBit) != 0;
  if (!ParseTocNames(p.Sub(kTocItemFixedSize, p.size - kTocItemFixedSize), kWhat, &item.group, &item.name, &error)) {
    return error;
  }
  return item;
}

// ---- Read ----

std::vector<uint8_t> EncodeParamReadRequest(uint16_t id) {
  std::vector<uint8_t> payload;
  AppendU16Le(payload, id);
  return EncodePacket(Port::kParam, kParamReadChannel, payload);
}

DecodeResult<uint16_t> DecodeParamReadRequest(ByteSpan bytes) {
  constexpr const char* kWhat = "param read request";
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamReadChannel, kWhat);
  if (!payload.ok()) return payload.error();
  DecodeError error;
  if (!CheckPayloadSize(payload.value(), kIdSize, kWhat, &error)) return error;
  return LoadU16Le(payload.value().data);
}

std::vector<uint8_t> EncodeParamReadReply(uint16_t id, ParamValueType type, double value) {
  std::vector<uint8_t> payload;
  AppendU16Le(payload, id);
  AppendU8(payload, kParamStatusOk);
  const std::vector<uint8_t> encoded = EncodeParamValue(type, value);
  payload.insert(payload.end(), encoded.begin(), encoded.end());
  return EncodePacket(Port::kParam, kParamReadChannel, payload);
}

DecodeResult<ParamReadReply> DecodeParamReadReply(ByteSpan bytes, ParamValueType type) {
  constexpr const char* kWhat = "param read reply";
  if (!IsParamValueType(static_cast<uint8_t>(type))) return Invalid(kWhat, "expected type is not a param type");
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamReadChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadMinimum(p, kReadReplyFixedSize, kWhat, &error)) return error;
  ParamReadReply reply;
  reply.id = LoadU16Le(p.data);
  reply.status = p.data[2];
  if (reply.status != kParamStatusOk) {
    if (!CheckPayloadSize(p, kReadReplyFixedSize, kWhat, &error)) return error;
    return reply;
  }
  if (!CheckPayloadSize(p, kReadReplyFixedSize + ParamValueSize(type), kWhat, &error)) return error;
  if (!DecodeParamValue(type, p.data + kReadReplyFixedSize, &reply.value)) return Invalid(kWhat, "non-finite value");
  return reply;
}

// ---- Write ----

std::vector<uint8_t> EncodeParamWrite(uint16_t id, ParamValueType type, double value) {
  std::vector<uint8_t> payload;
  AppendU16Le(payload, id);
  const std::vector<uint8_t> encoded = EncodeParamValue(type, value);
  payload.insert(payload.end(), encoded.begin(), encoded.end());
  return EncodePacket(Port::kParam, kParamWriteChannel, payload);
}

DecodeResult<ParamWrite> DecodeParamWrite(ByteSpan bytes, ParamValueType type) {
  constexpr const char* kWhat = "param write";
  if (!IsParamValueType(static_cast<uint8_t>(type))) return Invalid(kWhat, "expected type is not a param type");
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamWriteChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  DecodeError error;
  if (!CheckPayloadSize(p, kIdSize + ParamValueSize(type), kWhat, &error)) return error;
  ParamWrite write;
  write.id = LoadU16Le(p.data);
  if (!DecodeParamValue(type, p.data + kIdSize, &write.value)) return Invalid(kWhat, "non-finite value");
  return write;
}

DecodeResult<ParamWriteReply> DecodeParamWriteReply(ByteSpan bytes, ParamValueType type) {
  constexpr const char* kWhat = "param write reply";
  if (!IsParamValueType(static_cast<uint8_t>(type))) return Invalid(kWhat, "expected type is not a param type");
  const DecodeResult<ByteSpan> payload = DecodePayload(bytes, Port::kParam, kParamWriteChannel, kWhat);
  if (!payload.ok()) return payload.error();
  const ByteSpan p = payload.value();
  const size_t value_size = ParamValueSize(type);
  ParamWriteReply reply;
  DecodeError error;
  if (value_size != 1 && p.size == kIdSize + 1) {  // [u16 id][PARAM_NOT_FOUND]
    if (p.data[2] != kParamStatusNotFound) {
      return Invalid(kWhat, "3-byte reply with status " + std::to_string(p.data[2]) + ", expected 2");
    }
    reply.id = LoadU16Le(p.data);
    reply.found = false;
    return reply;
  }
  if (!CheckPayloadSize(p, kIdSize + value_size, kWhat, &error)) return error;
  reply.id = LoadU16Le(p.data);
  if (!DecodeParamValue(type, p.data + kIdSize, &reply.value)) return Invalid(kWhat, "non-finite value");
  return reply;
}

}  // namespace skyshield::crtp
