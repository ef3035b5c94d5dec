#include "cdr_fuzz_topics.h"

#include <stdexcept>

namespace skyshield::fuzz {

std::string CdrFuzzTopic(uint8_t selector) { return kCdrFuzzTopics[selector % kCdrFuzzTopics.size()]; }

uint8_t CdrFuzzSelector(const std::string& topic) {
  for (size_t i = 0; i < kCdrFuzzTopics.size(); ++i) {
    if (topic == kCdrFuzzTopics[i]) return static_cast<uint8_t>(i);
  }
  throw std::invalid_argument("not a topic of the fuzz table: '" + topic + "'");
}

}  // namespace skyshield::fuzz
