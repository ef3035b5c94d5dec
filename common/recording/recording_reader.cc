#include "recording/recording_reader.h"

#include <cerrno>
#include <cstring>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/util/delimited_message_util.h>

#include "recording/recording_format.h"

namespace skyshield::recording {

const char* ToString(RecordingEnd end) {
  switch (end) {
    case RecordingEnd::kNotYet: return "not_yet";
    case RecordingEnd::kClean: return "clean";
    case RecordingEnd::kTruncated: return "truncated";
    case RecordingEnd::kUnreadable: return "unreadable";
  }
  return "unreadable";
}

RecordingReader::RecordingReader(const std::string& path) : path_(path) {
  file_.open(path_, std::ios::binary);
  if (!file_) throw RecordingError("cannot open recording '" + path_ + "': " + std::strerror(errno));
  file_.seekg(0, std::ios::end);
  const std::streamoff size = file_.tellg();
  file_.seekg(0, std::ios::beg);
  if (size <= 0) throw RecordingError("'" + path_ + "' is empty, not a Skyshield recording");
  file_size_ = static_cast<uint64_t>(size);
  stream_ = std::make_unique<google::protobuf::io::IstreamInputStream>(&file_);

  bool clean_eof = false;
  {
    // One CodedInputStream per record: its destructor hands unread buffered bytes back to the stream, and
    // its int positions never overflow however long the file is.
    google::protobuf::io::CodedInputStream in(stream_.get());
    in.SetTotalBytesLimit(static_cast<int>(kMaxRecordBytes) + 16);
    if (!google::protobuf::util::ParseDelimitedFromCodedStream(&header_, &in, &clean_eof)) {
      throw RecordingError("'" + path_ + "' is not a Skyshield recording: its first record is not a readable header");
    }
    offset_ = static_cast<uint64_t>(in.CurrentPosition());
  }
  if (header_.magic() != kRecordingMagic) {
    throw RecordingError("'" + path_ + "' is not a Skyshield recording: header magic '" + header_.magic() +
                         "', expected '" + kRecordingMagic + "'");
  }
  if (header_.format_version() != kRecordingFormatVersion) {
    throw RecordingError("recording '" + path_ + "' has format version " + std::to_string(header_.format_version()) +
                         "; this build reads version " + std::to_string(kRecordingFormatVersion));
  }
}

RecordingReader::~RecordingReader() = default;

void RecordingReader::EndWith(RecordingEnd end, std::string detail) {
  end_ = end;
  end_detail_ = std::move(detail);
}

std::optional<proto::RecordedSample> RecordingReader::Next() {
  while (end_ == RecordingEnd::kNotYet) {
    const uint64_t start = offset_;
    const uint64_t remaining = file_size_ > start ? file_size_ - start : 0;
    if (remaining == 0) {
      EndWith(RecordingEnd::kClean, "");
      return std::nullopt;
    }
    google::protobuf::io::CodedInputStream in(stream_.get());
    in.SetTotalBytesLimit(static_cast<int>(kMaxRecordBytes) + 16);
    uint32_t length = 0;
    if (!in.ReadVarint32(&length)) {
      // A varint32 takes at most 5 bytes: failing with fewer left means the file stops inside it.
      if (remaining < 5) {
        EndWith(RecordingEnd::kTruncated, "the file ends inside the length prefix of the record at byte " + std::to_string(start));
      } else {
        EndWith(RecordingEnd::kUnreadable, "malformed length prefix at byte " + std::to_string(start));
      }
      return std::nullopt;
    }
    const auto prefix = static_cast<uint64_t>(in.CurrentPosition());
    if (length > kMaxRecordBytes) {
      EndWith(RecordingEnd::kUnreadable, "length prefix " + std::to_string(length) + " at byte " + std::to_string(start) +
                                             " exceeds the " + std::to_string(kMaxRecordBytes) + "-byte record limit");
      return std::nullopt;
    }
    if (length > remaining - prefix) {
      EndWith(RecordingEnd::kTruncated, "the record at byte " + std::to_string(start) + " needs " + std::to_string(length) +
                                            " bytes, the file has " + std::to_string(remaining - prefix) + " left");
      return std::nullopt;
    }
    std::string payload;
    if (!in.ReadString(&payload, static_cast<int>(length))) {
      // The size said the bytes were there; the file shrank or failed while being read.
      EndWith(RecordingEnd::kTruncated, "read failure inside the record at byte " + std::to_string(start));
      return std::nullopt;
    }
    offset_ = start + prefix + length;
    proto::RecordedSample sample;
    if (!sample.ParseFromString(payload) || sample.topic().empty() || sample.crc32() != RecordedSampleCrc32(sample)) {
      ++corrupt_;
      continue;
    }
    ++samples_;
    return sample;
  }
  return std::nullopt;
}

RecordingContents ReadRecording(const std::string& path) {
  RecordingReader reader(path);
  RecordingContents contents;
  contents.header = reader.header();
  while (auto sample = reader.Next()) contents.samples.push_back(std::move(*sample));
  contents.end = reader.end();
  contents.end_detail = reader.end_detail();
  contents.corrupt_records = reader.corrupt_records();
  return contents;
}

}  // namespace skyshield::recording
