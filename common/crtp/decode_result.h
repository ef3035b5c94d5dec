#pragma once

// The result type of every decoder in common/crtp: a typed value or a DecodeError (code + message). Decoders
// never throw on bad bytes and never read outside the span they are given; encoders throw
// std::invalid_argument on a violated precondition (see crtp_packet.h, "Errors").

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace skyshield::crtp {

/// A read-only view of bytes (C++17 has no std::span). Never owns; `data` may be null only when `size` is 0.
struct ByteSpan {
  const uint8_t* data = nullptr;
  size_t size = 0;

  /// The bytes [offset, offset + count); the caller has checked offset + count <= size.
  ByteSpan Sub(size_t offset, size_t count) const { return ByteSpan{data + offset, count}; }
};

/// Why bytes were refused.
enum class DecodeErrorCode {
  kTooShort,      ///< fewer bytes than the packet's layout needs (includes an empty span)
  kTooLong,       ///< more bytes than the packet's layout has (but within the CRTP limit)
  kOversize,      ///< a CRTP payload over 30 bytes, or a Crazyradio reply over 32 bytes
  kWrongPort,     ///< the header's port is not the packet's
  kWrongChannel,  ///< the header's channel is not the packet's
  kWrongType,     ///< the leading type / command byte is not the packet's
  kInvalidField,  ///< a field's value is outside its encoding (unknown variable type, missing NUL, ...)
};

/// A short name of `code` ("too short", "wrong port", ...).
const char* DecodeErrorCodeName(DecodeErrorCode code);

struct DecodeError {
  DecodeErrorCode code;
  std::string message;  ///< what was wrong, with the packet's name and the offending value
};

/// A decoded value of type T or the DecodeError that refused the bytes.
template <typename T>
class DecodeResult {
 public:
  DecodeResult(T value) : state_(std::move(value)) {}               // NOLINT(google-explicit-constructor)
  DecodeResult(DecodeError error) : state_(std::move(error)) {}     // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(state_); }
  /// @throws std::bad_variant_access when !ok() (a programmer error: check ok() first).
  const T& value() const { return std::get<T>(state_); }
  /// @throws std::bad_variant_access when ok().
  const DecodeError& error() const { return std::get<DecodeError>(state_); }

 private:
  std::variant<T, DecodeError> state_;
};

}  // namespace skyshield::crtp
