// libFuzzer target: bytes as a scenario's text-format Protobuf → config::ParseScenario (syntax, then every
// field validated). Its documented refusals are config::ScenarioSyntaxError and util::InputError; anything
// else escaping it is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "config/scenario_loader.h"
#include "util/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)config::ParseScenario(text, "fuzz.textproto");
  } catch (const config::ScenarioSyntaxError&) {
  } catch (const util::InputError&) {
  }
  return 0;
}
