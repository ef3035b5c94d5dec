#pragma once

// Unpacking of a log block's values (the bytes after [block id][u24 timestamp] of a log data packet) by the
// block's variable types, in the order the block was created with.
//
// Source: firmware src/modules/src/log.c logBlockTimed: each variable is appended in block order as its log
// type (little-endian integers of 1, 2 or 4 bytes, binary32 float, binary16 from single2half), with no padding;
// cflib/crazyflie/log.py LogConfig.unpack_log_data reads them back the same way.

#include <vector>

#include "crtp/decode_result.h"
#include "crtp/log_packets.h"

namespace skyshield::crtp {

/// The layout of one log block: its variable types in order and their total size in bytes.
class LogBlockLayout {
 public:
  /// @throws std::invalid_argument for an empty list, a type outside 1..8 or more than 26 value bytes.
  explicit LogBlockLayout(std::vector<LogVariableType> types);

  const std::vector<LogVariableType>& types() const { return types_; }
  size_t value_bytes() const { return value_bytes_; }

 private:
  std::vector<LogVariableType> types_;
  size_t value_bytes_ = 0;
};

/// One double per variable. Errors: values.size != layout.value_bytes() (kTooShort / kTooLong), a non-finite
/// float or FP16 value (kInvalidField: a reading the caller must not use).
DecodeResult<std::vector<double>> DecodeLogValues(const LogBlockLayout& layout, ByteSpan values);

/// The inverse, for tests and simulation: each value converted to its type (floats rounded to binary32 or
/// binary16).
/// @throws std::invalid_argument if the counts differ, a value is non-finite, an integer value is not an
///         integer or is outside its type's range, or a float value is outside binary32 (float) or ±65504 (FP16).
std::vector<uint8_t> EncodeLogValues(const LogBlockLayout& layout, const std::vector<double>& values);

}  // namespace skyshield::crtp
