// libFuzzer target: bytes as a recording file → recording::RecordingReader, every record read until the end.
// Opening may throw recording::RecordingError (its documented refusal of a file that is not a recording);
// Next() must never throw, whatever the framing, lengths or CRCs.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "recording/recording_format.h"
#include "recording/recording_reader.h"

namespace {

/// One file per fuzzing process, rewritten for every input, in $TMPDIR (deploy/fuzz.sh points it at its work
/// directory, removed at the end).
const std::string& InputPath() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("skyshield_fuzz_recording_" + std::to_string(getpid()) + ".rec"))
          .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace skyshield::recording;
  {
    std::ofstream out(InputPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();  // the fuzzer's own temp file: not a finding of the reader
  }
  try {
    RecordingReader reader(InputPath());
    while (std::optional<proto::RecordedSample> sample = reader.Next()) {
      (void)sample->cdr().size();
    }
    (void)ToString(reader.end());
  } catch (const RecordingError&) {
    // Not a recording: the documented refusal.
  }
  return 0;
}
