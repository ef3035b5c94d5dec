#pragma once

#include <cstring>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace skyshield::testing {

/// Bytes to publish as they are.
struct RawBytes {
  std::vector<unsigned char> bytes;
};

/// A TopicDataType that claims the name of one of the project's types but sends arbitrary bytes: what a
/// buggy or hostile participant would put on the wire. Receivers must drop (and count) them.
class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawPubSubType(const std::string& type_name) {
    setName(type_name.c_str());
    m_typeSize = 1024;
    m_isGetKeyDefined = true;  // the project's topics are keyed: a keyless writer would not even match
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* raw = static_cast<RawBytes*>(data);
    if (raw->bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, raw->bytes.data(), raw->bytes.size());
    payload->length = static_cast<uint32_t>(raw->bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* /*payload*/, void* /*data*/) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data]() { return static_cast<uint32_t>(static_cast<RawBytes*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawBytes(); }
  void deleteData(void* data) override { delete static_cast<RawBytes*>(data); }
  bool getKey(void* /*data*/, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool /*force_md5*/) override {
    for (size_t i = 0; i < 16; ++i) handle->value[i] = 0x5a;  // one made-up instance
    return true;
  }
};

}  // namespace skyshield::testing
