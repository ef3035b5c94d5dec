#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "recording/proto/recording.pb.h"

namespace skyshield::recording {

struct RecordingWriterOptions {
  /// Flush to the file after this many samples …
  uint64_t flush_every_samples = 100;
  /// … or when this much time passed since the last flush (checked at each Append).
  std::chrono::milliseconds flush_interval{250};
};

/// Writes a recording (recording/proto/recording.proto): the header first, then one delimited
/// RecordedSample per Append, flushed regularly, so that a run killed at any moment leaves a file whose
/// prefix up to the last flush is readable (RecordingReader reports a cut-off last record as truncated).
/// Not thread-safe: callers on several threads serialize their calls.
class RecordingWriter {
 public:
  /// Creates or truncates `path` and writes `header` (magic and format_version are set here), flushed at once.
  /// @throws std::invalid_argument if options.flush_every_samples is 0 or options.flush_interval negative.
  /// @throws RecordingError if the file cannot be created or the header not written.
  RecordingWriter(const std::string& path, proto::RecordingHeader header, RecordingWriterOptions options = {});
  /// Flushes and closes; never throws.
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Appends one sample; its crc32 is (re)computed here (RecordedSampleCrc32).
  /// @throws std::invalid_argument if topic or type_name is empty, or the record would exceed kMaxRecordBytes.
  /// @throws RecordingError on an I/O failure (e.g. disk full) or after Close().
  void Append(proto::RecordedSample sample);
  /// @throws RecordingError on an I/O failure.
  void Flush();
  /// Flushes and closes the file. Idempotent.
  /// @throws RecordingError on an I/O failure.
  void Close();

  const proto::RecordingHeader& header() const { return header_; }
  const std::string& path() const { return path_; }
  uint64_t samples() const { return samples_; }
  /// Samples appended per topic.
  const std::map<std::string, uint64_t>& samples_per_topic() const { return per_topic_; }

 private:
  void CheckStream(const char* what);

  std::string path_;
  proto::RecordingHeader header_;
  RecordingWriterOptions options_;
  std::ofstream out_;
  bool closed_ = false;
  uint64_t samples_ = 0;
  uint64_t unflushed_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
  std::map<std::string, uint64_t> per_topic_;
};

}  // namespace skyshield::recording
