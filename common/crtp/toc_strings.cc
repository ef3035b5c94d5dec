#include "crtp/toc_strings.h"

#include <cstring>
#include <stdexcept>

namespace skyshield::crtp {

void AppendTocNames(std::vector<uint8_t>& payload, const std::string& group, const std::string& name) {
  if (group.find('\0') != std::string::npos) throw std::invalid_argument("TOC group contains a NUL byte");
  if (name.find('\0') != std::string::npos) throw std::invalid_argument("TOC name contains a NUL byte");
  if (name.empty()) throw std::invalid_argument("TOC name is empty");
  payload.insert(payload.end(), group.begin(), group.end());
  payload.push_back(0);
  payload.insert(payload.end(), name.begin(), name.end());
  payload.push_back(0);
}

bool ParseTocNames(ByteSpan tail, const char* what, std::string* group, std::string* name, DecodeError* error) {
  const auto fail = [&](const char* why) {
    *error = DecodeError{DecodeErrorCode::kInvalidField, std::string(what) + ": " + why};
    return false;
  };
  if (tail.size == 0) return fail("no group and name");
  const void* group_end = std::memchr(tail.data, 0, tail.size);
  if (group_end == nullptr) return fail("group is not NUL-terminated");
  const size_t group_size = static_cast<size_t>(static_cast<const uint8_t*>(group_end) - tail.data);
  const size_t name_start = group_size + 1;
  const size_t name_room = tail.size - name_start;
  const void* name_end = name_room == 0 ? nullptr : std::memchr(tail.data + name_start, 0, name_room);
  if (name_end == nullptr) return fail("name is not NUL-terminated");
  const size_t name_size = static_cast<size_t>(static_cast<const uint8_t*>(name_end) - (tail.data + name_start));
  if (name_size == 0) return fail("name is empty");
  if (name_start + name_size + 1 != tail.size) {
    *error = DecodeError{DecodeErrorCode::kTooLong, std::string(what) + ": bytes after the name's NUL"};
    return false;
  }
  group->assign(reinterpret_cast<const char*>(tail.data), group_size);
  name->assign(reinterpret_cast<const char*>(tail.data + name_start), name_size);
  return true;
}

}  // namespace skyshield::crtp
