#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <gtest/gtest.h>

#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "recording/recording_writer.h"

namespace skyshield::recording {
namespace {

// A file name unique to the running test (ctest runs tests in parallel).
std::string TempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "skyshield_recording_" + info->test_suite_name() + "_" + info->name() + "_" + suffix;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string Delimited(const google::protobuf::MessageLite& message) {
  std::ostringstream out;
  EXPECT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(message, &out));
  return out.str();
}

// A frame with an arbitrary payload: varint length, then the bytes.
std::string RawFrame(const std::string& payload) {
  std::string out;
  {
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.WriteVarint32(static_cast<uint32_t>(payload.size()));
    coded.WriteString(payload);
  }
  return out;
}

proto::RecordingHeader TestHeader() {
  proto::RecordingHeader header;
  header.set_scenario_name("canyon");
  header.set_scenario_path("deploy/scenarios/canyon.textproto");
  header.set_scenario_text("name: \"canyon\"\n");
  header.set_mode(proto::SHIELD_MODE_LEARNED);
  header.set_seed(7);
  header.set_drone_id("cf1");
  header.set_domain_id(42);
  header.set_software_version("0.1.0");
  header.set_fastdds_version("Fast DDS 2.9.1");
  header.set_start_time_ns(1700000000000000000);
  header.set_qos("default");
  return header;
}

// Samples with random CDR-like bytes of random lengths (including zero bytes and empty payloads).
std::vector<proto::RecordedSample> RandomSamples(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  const std::vector<std::string> topics = {"state", "goal", "action_proposal", "disturbance_bounds", "command", "world", "truth", "health"};
  std::vector<proto::RecordedSample> samples;
  for (size_t i = 0; i < count; ++i) {
    std::string cdr(rng() % 40, '\0');
    for (char& c : cdr) c = static_cast<char>(rng() & 0xFFu);
    const std::string& topic = topics[rng() % topics.size()];
    samples.push_back(MakeRecordedSample(topic, "skyshield::msg::" + topic, 1700000000000000000 + static_cast<int64_t>(i) * 1000, cdr));
  }
  return samples;
}

std::string WriteRecording(const std::string& path, const std::vector<proto::RecordedSample>& samples) {
  RecordingWriter writer(path, TestHeader());
  for (const auto& s : samples) writer.Append(s);
  writer.Close();
  return ReadBytes(path);
}

void ExpectSameSample(const proto::RecordedSample& a, const proto::RecordedSample& b) {
  EXPECT_EQ(a.topic(), b.topic());
  EXPECT_EQ(a.type_name(), b.type_name());
  EXPECT_EQ(a.receive_time_ns(), b.receive_time_ns());
  EXPECT_EQ(a.cdr(), b.cdr());
  EXPECT_EQ(a.crc32(), b.crc32());
}

TEST(RecordingRoundTripTest, HeaderAndSamplesComeBackUnchanged) {
  const std::string path = TempPath("rec");
  const auto samples = RandomSamples(200, 1);
  RecordingWriter writer(path, TestHeader());
  for (const auto& s : samples) writer.Append(s);
  EXPECT_EQ(writer.samples(), samples.size());
  uint64_t per_topic_total = 0;
  for (const auto& [topic, n] : writer.samples_per_topic()) per_topic_total += n;
  EXPECT_EQ(per_topic_total, samples.size());
  writer.Close();

  const RecordingContents contents = ReadRecording(path);
  EXPECT_EQ(contents.header.magic(), kRecordingMagic);
  EXPECT_EQ(contents.header.format_version(), kRecordingFormatVersion);
  proto::RecordingHeader expected = TestHeader();
  expected.set_magic(kRecordingMagic);
  expected.set_format_version(kRecordingFormatVersion);
  EXPECT_EQ(contents.header.SerializeAsString(), expected.SerializeAsString());
  ASSERT_EQ(contents.samples.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) ExpectSameSample(contents.samples[i], samples[i]);
  EXPECT_EQ(contents.end, RecordingEnd::kClean);
  EXPECT_EQ(contents.corrupt_records, 0u);
  std::remove(path.c_str());
}

TEST(RecordingRoundTripTest, EmptyRecordingHasOnlyTheHeader) {
  const std::string path = TempPath("rec");
  WriteRecording(path, {});
  RecordingReader reader(path);
  EXPECT_EQ(reader.header().drone_id(), "cf1");
  EXPECT_FALSE(reader.Next().has_value());
  EXPECT_EQ(reader.end(), RecordingEnd::kClean);
  EXPECT_EQ(reader.samples(), 0u);
  std::remove(path.c_str());
}

TEST(RecordingRoundTripTest, WriterRecomputesTheChecksum) {
  const std::string path = TempPath("rec");
  proto::RecordedSample sample = MakeRecordedSample("state", "skyshield::msg::State", 5, "abc");
  sample.set_crc32(0);  // a stale checksum from the caller is not trusted
  WriteRecording(path, {sample});
  const RecordingContents contents = ReadRecording(path);
  ASSERT_EQ(contents.samples.size(), 1u);
  EXPECT_EQ(contents.samples[0].crc32(), RecordedSampleCrc32(sample));
  std::remove(path.c_str());
}

// Property: a recording cut at ANY byte after its header reads as exactly the whole records before the cut,
// ends clean at a record boundary and truncated elsewhere, never counts a cut record as corrupt.
TEST(RecordingTruncationTest, EveryPrefixReadsItsWholeRecords) {
  const std::string path = TempPath("full");
  const auto samples = RandomSamples(25, 2);
  const std::string bytes = WriteRecording(path, samples);
  proto::RecordingHeader header = TestHeader();
  header.set_magic(kRecordingMagic);
  header.set_format_version(kRecordingFormatVersion);
  std::vector<size_t> boundaries = {Delimited(header).size()};
  for (const auto& s : samples) boundaries.push_back(boundaries.back() + Delimited(s).size());
  ASSERT_EQ(boundaries.back(), bytes.size());

  const std::string cut_path = TempPath("cut");
  for (size_t cut = boundaries.front(); cut <= bytes.size(); ++cut) {
    WriteBytes(cut_path, bytes.substr(0, cut));
    RecordingReader reader(cut_path);
    size_t read = 0;
    while (auto s = reader.Next()) {
      ExpectSameSample(*s, samples[read]);
      ++read;
    }
    size_t whole = 0;
    while (whole + 1 < boundaries.size() && boundaries[whole + 1] <= cut) ++whole;
    const bool at_boundary = boundaries[whole] == cut;
    ASSERT_EQ(read, whole) << "cut at byte " << cut;
    EXPECT_EQ(reader.end(), at_boundary ? RecordingEnd::kClean : RecordingEnd::kTruncated) << "cut at byte " << cut;
    EXPECT_EQ(reader.corrupt_records(), 0u) << "cut at byte " << cut;
    if (!at_boundary) {
      EXPECT_NE(reader.end_detail().find(std::to_string(boundaries[whole])), std::string::npos) << reader.end_detail();
    }
  }
  std::remove(path.c_str());
  std::remove(cut_path.c_str());
}

TEST(RecordingTruncationTest, CutInsideTheHeaderIsRejected) {
  const std::string path = TempPath("full");
  const std::string bytes = WriteRecording(path, RandomSamples(3, 3));
  const std::string cut_path = TempPath("cut");
  WriteBytes(cut_path, bytes.substr(0, 10));
  EXPECT_THROW(RecordingReader{cut_path}, RecordingError);
  std::remove(path.c_str());
  std::remove(cut_path.c_str());
}

TEST(RecordingWriterTest, FlushedSamplesAreReadableWhileTheWriterIsOpen) {
  // What a run killed mid-way leaves: everything up to the last flush.
  const std::string path = TempPath("rec");
  RecordingWriterOptions options;
  options.flush_every_samples = 3;
  options.flush_interval = std::chrono::hours(1);
  RecordingWriter writer(path, TestHeader(), options);
  const auto samples = RandomSamples(7, 4);
  for (const auto& s : samples) writer.Append(s);
  {
    RecordingReader reader(path);
    size_t read = 0;
    while (auto s = reader.Next()) ExpectSameSample(*s, samples[read++]);
    EXPECT_GE(read, 6u);
    EXPECT_EQ(reader.corrupt_records(), 0u);
    EXPECT_NE(reader.end(), RecordingEnd::kUnreadable);
  }
  writer.Flush();
  EXPECT_EQ(ReadRecording(path).samples.size(), 7u);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, ZeroFlushIntervalFlushesEverySample) {
  const std::string path = TempPath("rec");
  RecordingWriterOptions options;
  options.flush_every_samples = 1000;
  options.flush_interval = std::chrono::milliseconds(0);
  RecordingWriter writer(path, TestHeader(), options);
  for (const auto& s : RandomSamples(5, 5)) writer.Append(s);
  const RecordingContents contents = ReadRecording(path);
  EXPECT_EQ(contents.samples.size(), 5u);
  EXPECT_EQ(contents.end, RecordingEnd::kClean);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, BadOptionsThrow) {
  const std::string path = TempPath("rec");
  RecordingWriterOptions zero_count;
  zero_count.flush_every_samples = 0;
  EXPECT_THROW(RecordingWriter(path, TestHeader(), zero_count), std::invalid_argument);
  RecordingWriterOptions negative;
  negative.flush_interval = std::chrono::milliseconds(-1);
  EXPECT_THROW(RecordingWriter(path, TestHeader(), negative), std::invalid_argument);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, UncreatableFileThrows) {
  EXPECT_THROW(RecordingWriter("/nonexistent-directory/x.rec", TestHeader()), RecordingError);
}

TEST(RecordingWriterTest, SampleWithoutTopicOrTypeThrows) {
  const std::string path = TempPath("rec");
  RecordingWriter writer(path, TestHeader());
  EXPECT_THROW(writer.Append(MakeRecordedSample("", "skyshield::msg::State", 1, "x")), std::invalid_argument);
  EXPECT_THROW(writer.Append(MakeRecordedSample("state", "", 1, "x")), std::invalid_argument);
  EXPECT_EQ(writer.samples(), 0u);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, OversizedSampleThrows) {
  const std::string path = TempPath("rec");
  RecordingWriter writer(path, TestHeader());
  EXPECT_THROW(writer.Append(MakeRecordedSample("world", "skyshield::msg::World", 1, std::string(kMaxRecordBytes, 'x'))),
               std::invalid_argument);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, AppendAfterCloseThrows) {
  const std::string path = TempPath("rec");
  RecordingWriter writer(path, TestHeader());
  writer.Close();
  writer.Close();  // idempotent
  EXPECT_THROW(writer.Append(MakeRecordedSample("state", "skyshield::msg::State", 1, "x")), RecordingError);
  std::remove(path.c_str());
}

TEST(RecordingWriterTest, FullDiskThrowsRecordingError) {
  std::ifstream probe("/dev/full");
  if (!probe) GTEST_SKIP() << "/dev/full not available";
  RecordingWriterOptions options;
  options.flush_interval = std::chrono::milliseconds(0);
  // The header is flushed at once, so the failure shows when it is written.
  EXPECT_THROW(RecordingWriter("/dev/full", TestHeader(), options), RecordingError);
}

// Corruption: records whose frame is intact but whose bytes are damaged are skipped and counted; the records
// around them are read.
TEST(RecordingCorruptionTest, DamagedRecordsAreCountedAndSkipped) {
  const std::string path = TempPath("rec");
  const auto samples = RandomSamples(12, 6);
  std::string bytes = Delimited([] {
    proto::RecordingHeader h = TestHeader();
    h.set_magic(kRecordingMagic);
    h.set_format_version(kRecordingFormatVersion);
    return h;
  }());
  std::vector<size_t> expected;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (i == 3) {
      // One flipped bit inside the topic name: parses, fails the CRC.
      proto::RecordedSample damaged = samples[i];
      std::string topic = damaged.topic();
      topic[0] = static_cast<char>(topic[0] ^ 0x01);
      damaged.set_topic(topic);
      bytes += Delimited(damaged);
    } else if (i == 6) {
      // One flipped bit in the receive time.
      proto::RecordedSample damaged = samples[i];
      damaged.set_receive_time_ns(damaged.receive_time_ns() ^ 0x100);
      bytes += Delimited(damaged);
    } else if (i == 8) {
      // Bytes that are not a protobuf message at all (wire type 7 does not exist).
      bytes += RawFrame(std::string(20, '\xFF'));
    } else if (i == 9) {
      // A whole record without a checksum.
      proto::RecordedSample damaged = samples[i];
      damaged.clear_crc32();
      bytes += Delimited(damaged);
    } else {
      bytes += Delimited(samples[i]);
      expected.push_back(i);
    }
  }
  WriteBytes(path, bytes);
  const RecordingContents contents = ReadRecording(path);
  EXPECT_EQ(contents.corrupt_records, 4u);
  EXPECT_EQ(contents.end, RecordingEnd::kClean);
  ASSERT_EQ(contents.samples.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) ExpectSameSample(contents.samples[i], samples[expected[i]]);
  std::remove(path.c_str());
}

// Property: any single flipped bit inside a sample's CDR bytes is caught by the CRC.
TEST(RecordingCorruptionTest, EveryBitFlipInTheCdrIsDetected) {
  const std::string path = TempPath("rec");
  const proto::RecordedSample sample = MakeRecordedSample("command", "skyshield::msg::Command", 99, std::string("\x00\x01\x02\x03\x04\x05\x06\x07", 8));
  const std::string clean = WriteRecording(path, {sample});
  const size_t cdr_at = clean.find(sample.cdr());
  ASSERT_NE(cdr_at, std::string::npos);
  for (size_t byte = 0; byte < sample.cdr().size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string bytes = clean;
      bytes[cdr_at + byte] = static_cast<char>(bytes[cdr_at + byte] ^ (1 << bit));
      WriteBytes(path, bytes);
      const RecordingContents contents = ReadRecording(path);
      EXPECT_TRUE(contents.samples.empty()) << "byte " << byte << " bit " << bit;
      EXPECT_EQ(contents.corrupt_records, 1u);
    }
  }
  std::remove(path.c_str());
}

TEST(RecordingCorruptionTest, BrokenLengthPrefixEndsAsUnreadable) {
  const std::string path = TempPath("rec");
  const auto samples = RandomSamples(3, 7);
  const std::string clean = WriteRecording(path, samples);
  // Five bytes that all carry the continuation bit are no varint32.
  WriteBytes(path, clean + std::string(8, '\xFF'));
  RecordingContents contents = ReadRecording(path);
  EXPECT_EQ(contents.samples.size(), 3u);
  EXPECT_EQ(contents.end, RecordingEnd::kUnreadable);
  EXPECT_NE(contents.end_detail.find(std::to_string(clean.size())), std::string::npos) << contents.end_detail;

  // A length far beyond the record limit.
  std::string huge;
  {
    google::protobuf::io::StringOutputStream stream(&huge);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.WriteVarint32(kMaxRecordBytes + 1);
  }
  WriteBytes(path, clean + huge + std::string(100, 'x'));
  contents = ReadRecording(path);
  EXPECT_EQ(contents.samples.size(), 3u);
  EXPECT_EQ(contents.end, RecordingEnd::kUnreadable);
  std::remove(path.c_str());
}

TEST(RecordingHeaderTest, MissingFileIsRejected) {
  EXPECT_THROW(RecordingReader{"/nonexistent-directory/none.rec"}, RecordingError);
}

TEST(RecordingHeaderTest, EmptyFileIsRejected) {
  const std::string path = TempPath("rec");
  WriteBytes(path, "");
  EXPECT_THROW(RecordingReader{path}, RecordingError);
  std::remove(path.c_str());
}

TEST(RecordingHeaderTest, OtherFilesAreRejected) {
  const std::string path = TempPath("rec");
  WriteBytes(path, "name: \"canyon\"\nworld { }\n");
  EXPECT_THROW(RecordingReader{path}, RecordingError);
  // Samples without a header: rejected whatever their bytes …
  std::string bytes;
  for (const auto& s : RandomSamples(3, 8)) bytes += Delimited(s);
  WriteBytes(path, bytes);
  EXPECT_THROW(RecordingReader{path}, RecordingError);
  // … and with text-only fields the first record parses as a header, whose magic is wrong.
  WriteBytes(path, Delimited(MakeRecordedSample("state", "skyshield::msg::State", 1, "cdr")));
  try {
    RecordingReader reader(path);
    ADD_FAILURE() << "a headerless file was accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(RecordingHeaderTest, OtherFormatVersionIsRejected) {
  const std::string path = TempPath("rec");
  proto::RecordingHeader header = TestHeader();
  header.set_magic(kRecordingMagic);
  header.set_format_version(kRecordingFormatVersion + 1);
  WriteBytes(path, Delimited(header) + Delimited(MakeRecordedSample("state", "skyshield::msg::State", 1, "x")));
  try {
    RecordingReader reader(path);
    ADD_FAILURE() << "a version " << header.format_version() << " file was accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("format version " + std::to_string(kRecordingFormatVersion + 1)), std::string::npos)
        << e.what();
  }
  header.set_format_version(0);
  WriteBytes(path, Delimited(header));
  EXPECT_THROW(RecordingReader{path}, RecordingError);
  std::remove(path.c_str());
}

TEST(RecordingEndTest, Names) {
  EXPECT_STREQ(ToString(RecordingEnd::kNotYet), "not_yet");
  EXPECT_STREQ(ToString(RecordingEnd::kClean), "clean");
  EXPECT_STREQ(ToString(RecordingEnd::kTruncated), "truncated");
  EXPECT_STREQ(ToString(RecordingEnd::kUnreadable), "unreadable");
}

}  // namespace
}  // namespace skyshield::recording
