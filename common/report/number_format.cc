#include "report/number_format.h"

#include <cmath>
#include <cstdio>

namespace skyshield::report {

nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

std::string FormatNumber(double value, const char* format, double scale) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), format, scale * value);
  return text;
}

std::string FormatNumber(const nlohmann::json& value, const char* format, double scale) {
  return value.is_number() ? FormatNumber(value.get<double>(), format, scale) : std::string("n/a");
}

std::string FormatPercent(double ratio) { return FormatNumber(ratio, "%.1f %%", 100.0); }

std::string FormatPercent(const nlohmann::json& ratio) { return FormatNumber(ratio, "%.1f %%", 100.0); }

}  // namespace skyshield::report
