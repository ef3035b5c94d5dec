#pragma once

#include <string>

#include <nlohmann/json.hpp>

// How the reports write numbers: JSON null for what was not measured, and the printf formats of the page,
// the figures' titles and the command lines' summaries ("n/a" where a number is missing).

namespace skyshield::report {

/// `value` as JSON, or null if it is not finite (summary.json's "not measured").
nlohmann::json NumberOrNull(double value);

/// `format` (one printf double conversion) applied to scale · value; "n/a" if value is not finite.
std::string FormatNumber(double value, const char* format, double scale = 1.0);
/// As above for a JSON value; "n/a" if it is not a number (null: not measured).
std::string FormatNumber(const nlohmann::json& value, const char* format, double scale = 1.0);

/// A ratio as a percentage with one decimal, "63.1 %"; "n/a" if not finite (or, for JSON, not a number).
std::string FormatPercent(double ratio);
std::string FormatPercent(const nlohmann::json& ratio);

}  // namespace skyshield::report
