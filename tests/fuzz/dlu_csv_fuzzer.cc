// libFuzzer target: bytes as the `skyshield dlu` CSV → report::ParseDluCsv. Its only documented refusal is
// report::CsvFormatError.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "report/dlu_replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)report::ParseDluCsv(in);
  } catch (const report::CsvFormatError&) {
  }
  return 0;
}
