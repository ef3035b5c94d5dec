#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <google/protobuf/io/zero_copy_stream_impl.h>

#include "recording/proto/recording.pb.h"

namespace skyshield::recording {

/// How reading a recording ended.
enum class RecordingEnd {
  kNotYet,      ///< more records may follow
  kClean,       ///< the last record ended exactly at the end of the file
  kTruncated,   ///< the file ends inside a record (a run killed mid-write): everything before it was read
  kUnreadable,  ///< a length prefix is malformed or implausibly large: the records after it cannot be framed
};

/// "not_yet", "clean", "truncated", "unreadable".
const char* ToString(RecordingEnd end);

/// Reads a recording written by RecordingWriter. The header is checked when opening; samples are then read
/// one at a time. Damage never crashes and is never decoded: a record whose frame is intact but whose bytes
/// do not parse or fail the CRC-32 is skipped and counted as corrupt; a file cut inside a record ends as
/// kTruncated; a broken length prefix ends as kUnreadable (end_detail() says where).
class RecordingReader {
 public:
  /// @throws RecordingError if the file cannot be opened or is empty, its first record is not a
  ///         RecordingHeader (unparsable, truncated, or without kRecordingMagic), or its format_version is not
  ///         kRecordingFormatVersion.
  explicit RecordingReader(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const proto::RecordingHeader& header() const { return header_; }

  /// The next intact sample, or std::nullopt once the end is reached (then end() says how). Never throws on
  /// bad data.
  std::optional<proto::RecordedSample> Next();

  RecordingEnd end() const { return end_; }
  /// For kTruncated and kUnreadable: what was found at which byte offset; empty otherwise.
  const std::string& end_detail() const { return end_detail_; }
  uint64_t samples() const { return samples_; }
  uint64_t corrupt_records() const { return corrupt_; }
  /// Bytes consumed so far (header and records, whole records only).
  uint64_t offset() const { return offset_; }

 private:
  void EndWith(RecordingEnd end, std::string detail);

  std::string path_;
  std::ifstream file_;
  std::unique_ptr<google::protobuf::io::IstreamInputStream> stream_;
  uint64_t file_size_ = 0;
  uint64_t offset_ = 0;
  proto::RecordingHeader header_;
  RecordingEnd end_ = RecordingEnd::kNotYet;
  std::string end_detail_;
  uint64_t samples_ = 0;
  uint64_t corrupt_ = 0;
};

/// A whole recording in memory.
struct RecordingContents {
  proto::RecordingHeader header;
  std::vector<proto::RecordedSample> samples;
  RecordingEnd end = RecordingEnd::kClean;
  std::string end_detail;
  uint64_t corrupt_records = 0;
};

/// Reads every sample of `path` with RecordingReader.
/// @throws RecordingError as RecordingReader's constructor.
RecordingContents ReadRecording(const std::string& path);

}  // namespace skyshield::recording
