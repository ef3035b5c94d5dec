#pragma once

#include <string>

// Numbers in error messages: the one spelling of a double that reads back as the same double.

namespace skyshield::util {

/// `v` with 17 significant digits (std::ostream, precision 17): parses back to exactly `v`.
std::string ExactNumberText(double v);

}  // namespace skyshield::util
