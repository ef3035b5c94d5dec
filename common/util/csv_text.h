#pragma once

#include <string>
#include <vector>

// The text of comma-separated files the tools read (`skyshield dlu`'s recordings, `skyshield fly --trace`).

namespace skyshield::util {

/// `s` without leading and trailing blanks (space, tab, carriage return).
std::string TrimBlanks(const std::string& s);

/// The fields of one CSV line, each trimmed (no quoting); a trailing comma gives a last, empty field.
std::vector<std::string> SplitCsvLine(const std::string& line);

/// Parses the whole of `s` as a number (strtod: "nan" and "inf" are numbers); false on an empty string, trailing
/// characters or an out-of-range value.
bool ParseCsvNumber(const std::string& s, double* v);

}  // namespace skyshield::util
