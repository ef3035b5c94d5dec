#pragma once

#include <string>

// The checks every tool makes before it reads an input file, so that each says the same thing.

namespace skyshield::util {

/// @throws InputError (InputError::ForFile) if `path` does not exist ("does not exist"), is a directory ("is
///         a directory"), or cannot be opened for reading ("cannot be read: <reason>").
void RequireReadableFile(const std::string& path);

}  // namespace skyshield::util
