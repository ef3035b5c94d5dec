#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <array>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/participant.h"
#include "dds/qos_profiles.h"

namespace skyshield::dds {

/// A DataWriter of one generated type on one topic, with QoS from the profile `<topic>_writer`
/// (or an explicit profile name).
template <typename PubSubType>
class TypedWriter {
 public:
  using Message = typename PubSubType::type;

  /// In `publisher` (one of the participant's, e.g. Participant::PublisherIn a partition), or its default one.
  /// @throws std::runtime_error if the writer cannot be created (e.g. missing profile, denied by permissions).
  TypedWriter(Participant& participant, const std::string& topic, const std::string& profile = "",
              eprosima::fastdds::dds::Publisher* publisher = nullptr)
      : publisher_(publisher != nullptr ? *publisher : participant.publisher()) {
    auto& t = participant.template TopicOf<PubSubType>(topic);
    const std::string name = profile.empty() ? WriterProfile(topic) : profile;
    writer_ = publisher_.create_datawriter_with_profile(&t, name, nullptr, eprosima::fastdds::dds::StatusMask::none());
    if (writer_ == nullptr) throw std::runtime_error("cannot create a writer on '" + topic + "' with profile '" + name + "'");
  }
  ~TypedWriter() { publisher_.delete_datawriter(writer_); }
  TypedWriter(const TypedWriter&) = delete;
  TypedWriter& operator=(const TypedWriter&) = delete;

  /// False if Fast DDS refused the sample (history full past the blocking time, entity deleted).
  bool Write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  /// Blocks until every matched reliable reader acknowledged every sample written, or the timeout passes
  /// (DataWriter::wait_for_acknowledgments). A process about to exit calls it for its last samples: once the
  /// writer is gone, a sample whose first transmission was lost can no longer be repaired.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
    const auto ms = std::max<std::chrono::milliseconds::rep>(0, timeout.count());
    const eprosima::fastrtps::Duration_t max_wait(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>((ms % 1000) * 1000000));
    return writer_->wait_for_acknowledgments(max_wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  /// Polls until at least `count` readers matched or the timeout passes.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_readers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  eprosima::fastdds::dds::Publisher& publisher_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A DataReader of one generated type that hands every valid sample to a callback (on a Fast DDS thread:
/// the callback must be thread-safe, typically by posting to the service's event loop).
template <typename PubSubType>
class TypedReader {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(Message&&)>;
  /// With the writer of each sample.
  using SourcedCallback = std::function<void(Message&&, const WriterGuid&)>;

  /// @throws std::runtime_error if the reader cannot be created.
  TypedReader(Participant& participant, const std::string& topic, Callback callback, const std::string& profile = "",
              eprosima::fastdds::dds::Subscriber* subscriber = nullptr)
      : TypedReader(participant, topic,
                    SourcedCallback([callback = std::move(callback)](Message&& m, const WriterGuid&) { callback(std::move(m)); }),
                    profile, subscriber) {}
  /// In `subscriber` (one of the participant's, e.g. Participant::SubscriberIn a partition), or its default one.
  /// @throws std::runtime_error if the reader cannot be created.
  TypedReader(Participant& participant, const std::string& topic, SourcedCallback callback, const std::string& profile = "",
              eprosima::fastdds::dds::Subscriber* subscriber = nullptr)
      : subscriber_(subscriber != nullptr ? *subscriber : participant.subscriber()),
        malformed_(participant.MalformedCounter(topic)),
        listener_(std::move(callback)) {
    auto& t = participant.template TopicOf<PubSubType>(topic);
    const std::string name = profile.empty() ? ReaderProfile(topic) : profile;
    reader_ = subscriber_.create_datareader_with_profile(&t, name, &listener_, eprosima::fastdds::dds::StatusMask::data_available());
    if (reader_ == nullptr) throw std::runtime_error("cannot create a reader on '" + topic + "' with profile '" + name + "'");
  }
  ~TypedReader() {
    reader_->set_listener(nullptr);
    subscriber_.delete_datareader(reader_);
  }
  TypedReader(const TypedReader&) = delete;
  TypedReader& operator=(const TypedReader&) = delete;

  /// Payloads of this topic that failed to deserialize (all readers of the topic in this participant share
  /// one type, and so one count).
  uint64_t malformed() const { return malformed_->load(std::memory_order_relaxed); }

  /// Samples the middleware reports lost for this reader (SAMPLE_LOST: a writer's sequence number skipped, e.g.
  /// a KEEP_LAST writer superseded a sample before this reader took it), since the reader was created. An upper
  /// bound of what it missed, not an exact count: with Fast DDS 2.9.1 a recorder stopped (SIGSTOP) for 2 s
  /// counted 100 samples per loop topic lost and yet recorded every one of them.
  uint64_t lost() const {
    eprosima::fastdds::dds::SampleLostStatus status;
    if (reader_->get_sample_lost_status(status) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return 0;
    return static_cast<uint64_t>(std::max(0, status.total_count));
  }

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  bool WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_writers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(SourcedCallback callback) : callback_(std::move(callback)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      Message message;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&message, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          WriterGuid writer;
          for (size_t i = 0; i < writer.size(); ++i) writer[i] = info.publication_handle.value[i];
          callback_(std::move(message), writer);
        }
        message = Message();
      }
    }

   private:
    SourcedCallback callback_;
  };

  eprosima::fastdds::dds::Subscriber& subscriber_;
  std::shared_ptr<std::atomic<uint64_t>> malformed_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace skyshield::dds
