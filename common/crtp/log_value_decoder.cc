#include "crtp/log_value_decoder.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "crtp/encode_checks.h"
#include "crtp/half_float.h"
#include "crtp/little_endian.h"

namespace skyshield::crtp {
namespace {

/// [minimum, maximum] of an integer log type.
void IntegerRange(LogVariableType type, double* minimum, double* maximum) {
  switch (type) {
    case LogVariableType::kUint8: *minimum = 0; *maximum = 255; return;
    case LogVariableType::kUint16: *minimum = 0; *maximum = 65535; return;
    case LogVariableType::kUint32: *minimum = 0; *maximum = 4294967295.0; return;
    case LogVariableType::kInt8: *minimum = -128; *maximum = 127; return;
    case LogVariableType::kInt16: *minimum = -32768; *maximum = 32767; return;
    case LogVariableType::kInt32: *minimum = -2147483648.0; *maximum = 2147483647.0; return;
    case LogVariableType::kFloat:
    case LogVariableType::kFp16: break;
  }
  throw std::invalid_argument("not an integer log type");
}

}  // namespace

LogBlockLayout::LogBlockLayout(std::vector<LogVariableType> types) : types_(std::move(types)) {
  if (types_.empty()) throw std::invalid_argument("log block layout has no variables");
  for (LogVariableType type : types_) value_bytes_ += LogVariableSize(type);  // throws for a type outside 1..8
  if (value_bytes_ > kMaxLogValueBytes) {
    throw std::invalid_argument("log block layout needs " + std::to_string(value_bytes_) +
                                " value bytes, at most 26");
  }
}

DecodeResult<std::vector<double>> DecodeLogValues(const LogBlockLayout& layout, ByteSpan values) {
  DecodeError error;
  if (!CheckPayloadSize(values, layout.value_bytes(), "log values", &error)) return error;
  std::vector<double> out;
  out.reserve(layout.types().size());
  const uint8_t* p = values.data;
  for (LogVariableType type : layout.types()) {
    double value = 0;
    switch (type) {
      case LogVariableType::kUint8: value = p[0]; break;
      case LogVariableType::kUint16: value = LoadU16Le(p); break;
      case LogVariableType::kUint32: value = LoadU32Le(p); break;
      case LogVariableType::kInt8: value = static_cast<int8_t>(p[0]); break;
      case LogVariableType::kInt16: value = static_cast<int16_t>(LoadU16Le(p)); break;
      case LogVariableType::kInt32: value = static_cast<int32_t>(LoadU32Le(p)); break;
      case LogVariableType::kFloat: value = LoadF32Le(p); break;
      case LogVariableType::kFp16: value = HalfToFloat(LoadU16Le(p)); break;
    }
    if (!std::isfinite(value)) {
      return DecodeError{DecodeErrorCode::kInvalidField,
                         "log values: variable " + std::to_string(out.size()) + " is not finite"};
    }
    out.push_back(value);
    p += LogVariableSize(type);
  }
  return out;
}

std::vector<uint8_t> EncodeLogValues(const LogBlockLayout& layout, const std::vector<double>& values) {
  if (values.size() != layout.types().size()) {
    throw std::invalid_argument("log values: " + std::to_string(values.size()) + " values for " +
                                std::to_string(layout.types().size()) + " variables");
  }
  std::vector<uint8_t> out;
  out.reserve(layout.value_bytes());
  for (size_t i = 0; i < values.size(); ++i) {
    const LogVariableType type = layout.types()[i];
    const double value = RequireFinite(values[i], "log value");
    if (type == LogVariableType::kFloat) {
      AppendF32Le(out, RequireFiniteFloat(value, "log float value"));
      continue;
    }
    if (type == LogVariableType::kFp16) {
      if (std::fabs(value) > 65504.0) {
        throw std::invalid_argument("log FP16 value must be within ±65504, got " + std::to_string(value));
      }
      AppendU16Le(out, FloatToHalf(static_cast<float>(value)));
      continue;
    }
    double minimum = 0, maximum = 0;
    IntegerRange(type, &minimum, &maximum);
    if (value != std::floor(value) || value < minimum || value > maximum) {
      throw std::invalid_argument("log value " + std::to_string(value) + " does not fit log type " +
                                  std::to_string(static_cast<int>(type)));
    }
    const auto bits = static_cast<int64_t>(value);
    switch (LogVariableSize(type)) {
      case 1: AppendU8(out, static_cast<uint8_t>(bits & 0xFF)); break;
      case 2: AppendU16Le(out, static_cast<uint16_t>(bits & 0xFFFF)); break;
      default: AppendU32Le(out, static_cast<uint32_t>(bits & 0xFFFFFFFF)); break;
    }
  }
  return out;
}

}  // namespace skyshield::crtp
