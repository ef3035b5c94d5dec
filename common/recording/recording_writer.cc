#include "recording/recording_writer.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <google/protobuf/util/delimited_message_util.h>

#include "recording/recording_format.h"

namespace skyshield::recording {

RecordingWriter::RecordingWriter(const std::string& path, proto::RecordingHeader header, RecordingWriterOptions options)
    : path_(path), header_(std::move(header)), options_(options) {
  if (options_.flush_every_samples == 0) throw std::invalid_argument("RecordingWriter: flush_every_samples must be >= 1, got 0");
  if (options_.flush_interval.count() < 0) {
    throw std::invalid_argument("RecordingWriter: flush_interval must be >= 0 ms, got " +
                                std::to_string(options_.flush_interval.count()));
  }
  header_.set_magic(kRecordingMagic);
  header_.set_format_version(kRecordingFormatVersion);
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw RecordingError("cannot create recording '" + path_ + "': " + std::strerror(errno));
  if (!google::protobuf::util::SerializeDelimitedToOstream(header_, &out_)) {
    throw RecordingError("cannot write the header of recording '" + path_ + "'");
  }
  out_.flush();
  CheckStream("the header");
  last_flush_ = std::chrono::steady_clock::now();
}

RecordingWriter::~RecordingWriter() {
  try {
    Close();
  } catch (...) {
    // A destructor must not throw; the file keeps whatever was flushed.
  }
}

void RecordingWriter::CheckStream(const char* what) {
  if (!out_.good()) throw RecordingError("cannot write " + std::string(what) + " to recording '" + path_ + "'");
}

void RecordingWriter::Append(proto::RecordedSample sample) {
  if (closed_) throw RecordingError("recording '" + path_ + "' is closed");
  if (sample.topic().empty()) throw std::invalid_argument("RecordingWriter::Append: empty topic");
  if (sample.type_name().empty()) throw std::invalid_argument("RecordingWriter::Append: empty type_name (topic '" + sample.topic() + "')");
  sample.set_crc32(RecordedSampleCrc32(sample));
  const size_t bytes = sample.ByteSizeLong();
  if (bytes > kMaxRecordBytes) {
    throw std::invalid_argument("RecordingWriter::Append: a " + std::to_string(bytes) + "-byte record exceeds " +
                                std::to_string(kMaxRecordBytes) + " bytes (topic '" + sample.topic() + "')");
  }
  if (!google::protobuf::util::SerializeDelimitedToOstream(sample, &out_)) {
    throw RecordingError("cannot serialize a '" + sample.topic() + "' sample to recording '" + path_ + "'");
  }
  CheckStream("a sample");
  ++samples_;
  ++per_topic_[sample.topic()];
  ++unflushed_;
  if (unflushed_ >= options_.flush_every_samples || std::chrono::steady_clock::now() - last_flush_ >= options_.flush_interval) {
    Flush();
  }
}

void RecordingWriter::Flush() {
  if (closed_) return;
  out_.flush();
  CheckStream("buffered samples");
  unflushed_ = 0;
  last_flush_ = std::chrono::steady_clock::now();
}

void RecordingWriter::Close() {
  if (closed_) return;
  Flush();
  closed_ = true;
  out_.close();
  if (out_.fail()) throw RecordingError("cannot close recording '" + path_ + "'");
}

}  // namespace skyshield::recording
