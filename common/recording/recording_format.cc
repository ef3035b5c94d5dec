#include "recording/recording_format.h"

#include <array>

namespace skyshield::recording {
namespace {

// Byte-wise table of the reflected polynomial 0xEDB88320 (Sarwate 1988).
constexpr std::array<uint32_t, 256> MakeCrc32Table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<uint32_t, 256> kCrc32Table = MakeCrc32Table();

}  // namespace

uint32_t Crc32(std::string_view bytes, uint32_t crc) {
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (const char byte : bytes) c = kCrc32Table[(c ^ static_cast<uint8_t>(byte)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

uint32_t RecordedSampleCrc32(const proto::RecordedSample& sample) {
  static constexpr char kSeparator[1] = {'\0'};
  char time_le[8];
  const auto t = static_cast<uint64_t>(sample.receive_time_ns());
  for (int i = 0; i < 8; ++i) time_le[i] = static_cast<char>((t >> (8 * i)) & 0xFFu);
  uint32_t crc = Crc32(sample.topic());
  crc = Crc32(std::string_view(kSeparator, 1), crc);
  crc = Crc32(sample.type_name(), crc);
  crc = Crc32(std::string_view(kSeparator, 1), crc);
  crc = Crc32(std::string_view(time_le, 8), crc);
  return Crc32(sample.cdr(), crc);
}

proto::RecordedSample MakeRecordedSample(std::string topic, std::string type_name, int64_t receive_time_ns,
                                         std::string cdr) {
  proto::RecordedSample sample;
  sample.set_topic(std::move(topic));
  sample.set_type_name(std::move(type_name));
  sample.set_receive_time_ns(receive_time_ns);
  sample.set_cdr(std::move(cdr));
  sample.set_crc32(RecordedSampleCrc32(sample));
  return sample;
}

const char* ShieldModeName(proto::ShieldMode mode) {
  switch (mode) {
    case proto::SHIELD_MODE_LEARNED: return "learned";
    case proto::SHIELD_MODE_RESTRICTIVE: return "restrictive";
    case proto::SHIELD_MODE_FIXED_BOX: return "fixed_box";
    case proto::SHIELD_MODE_LEARNED_CALIBRATED: return "learned_calibrated";
    default: return "unspecified";
  }
}

proto::ShieldMode ShieldModeFromName(const std::string& name) {
  if (name == "learned") return proto::SHIELD_MODE_LEARNED;
  if (name == "restrictive") return proto::SHIELD_MODE_RESTRICTIVE;
  if (name == "fixed_box") return proto::SHIELD_MODE_FIXED_BOX;
  if (name == "learned_calibrated") return proto::SHIELD_MODE_LEARNED_CALIBRATED;
  throw std::invalid_argument("unknown shield mode '" + name +
                              "' (expected learned, restrictive, fixed_box or learned_calibrated)");
}

}  // namespace skyshield::recording
