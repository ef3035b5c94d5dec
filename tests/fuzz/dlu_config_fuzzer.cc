// libFuzzer target: bytes as the `skyshield dlu` JSON config → nlohmann::json::parse →
// report::ParseDluReplayConfigJson → DluReplayConfig::Validate. The parse step may throw
// nlohmann::json::exception; the reader and Validate only std::invalid_argument.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "report/dlu_replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield;
  std::optional<nlohmann::json> document;
  try {
    document = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  try {
    report::ParseDluReplayConfigJson(*document).Validate();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
