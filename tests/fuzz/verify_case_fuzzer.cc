// libFuzzer target: bytes as a `skyshield verify` case → nlohmann::json::parse → cli::ParseVerifyCase. The
// JSON parse step may throw nlohmann::json::exception (not JSON), the parser only util::InputError.

#include <cstddef>
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "skyshield/verify_case.h"
#include "util/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield;
  std::optional<nlohmann::json> document;
  try {
    document = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  try {
    (void)cli::ParseVerifyCase(*document);
  } catch (const util::InputError&) {
  }
  return 0;
}
