#pragma once

// The "[group NUL][name NUL]" tail of a TOC item reply, shared by the log and param TOCs (firmware log.c and
// param_logic.c logTOCProcess / paramTOCProcess write it the same way).

#include <string>
#include <vector>

#include "crtp/decode_result.h"

namespace skyshield::crtp {

/// Appends group, NUL, name, NUL. @throws std::invalid_argument if either contains NUL or the name is empty.
void AppendTocNames(std::vector<uint8_t>& payload, const std::string& group, const std::string& name);

/// Parses `tail` as exactly [group NUL][name NUL]: kInvalidField for a missing NUL or an empty name, kTooLong
/// for bytes after the name's NUL. Returns true and fills group and name if it fits.
bool ParseTocNames(ByteSpan tail, const char* what, std::string* group, std::string* name, DecodeError* error);

}  // namespace skyshield::crtp
