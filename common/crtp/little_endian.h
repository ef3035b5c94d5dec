#pragma once

// Little-endian loads and stores of the CRTP wire format (all Crazyflie fields are little-endian, floats IEEE-754
// binary32). Loads read exactly sizeof(T) bytes from `p`: the caller has checked the length first.

#include <cstdint>
#include <cstring>
#include <vector>

namespace skyshield::crtp {

inline uint16_t LoadU16Le(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

inline uint32_t LoadU24Le(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16);
}

inline uint32_t LoadU32Le(const uint8_t* p) { return LoadU24Le(p) | (static_cast<uint32_t>(p[3]) << 24); }

inline uint64_t LoadU64Le(const uint8_t* p) {
  return static_cast<uint64_t>(LoadU32Le(p)) | (static_cast<uint64_t>(LoadU32Le(p + 4)) << 32);
}

inline float LoadF32Le(const uint8_t* p) {
  const uint32_t bits = LoadU32Le(p);
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

inline double LoadF64Le(const uint8_t* p) {
  const uint64_t bits = LoadU64Le(p);
  double value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

inline void AppendU8(std::vector<uint8_t>& out, uint8_t v) { out.push_back(v); }

inline void AppendU16Le(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v & 0xFF));
  out.push_back(static_cast<uint8_t>(v >> 8));
}

inline void AppendU32Le(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<uint8_t>((v >> shift) & 0xFF));
}

inline void AppendU64Le(std::vector<uint8_t>& out, uint64_t v) {
  for (int shift = 0; shift < 64; shift += 8) out.push_back(static_cast<uint8_t>((v >> shift) & 0xFF));
}

inline void AppendF32Le(std::vector<uint8_t>& out, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  AppendU32Le(out, bits);
}

inline void AppendF64Le(std::vector<uint8_t>& out, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  AppendU64Le(out, bits);
}

}  // namespace skyshield::crtp
