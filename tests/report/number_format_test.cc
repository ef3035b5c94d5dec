// The reports' number formatting: null for what was not measured, "n/a" where a number is missing.
#include "report/number_format.h"

#include <limits>

#include <gtest/gtest.h>

namespace skyshield::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NumberFormatTest, NonFiniteNumbersAreNull) {
  EXPECT_EQ(NumberOrNull(0.25), nlohmann::json(0.25));
  EXPECT_TRUE(NumberOrNull(kNaN).is_null());
  EXPECT_TRUE(NumberOrNull(kInf).is_null());
}

TEST(NumberFormatTest, PercentHasOneDecimalAndASpace) {
  EXPECT_EQ(FormatPercent(0.631), "63.1 %");
  EXPECT_EQ(FormatPercent(0.0), "0.0 %");
  EXPECT_EQ(FormatPercent(kNaN), "n/a");
  EXPECT_EQ(FormatPercent(nlohmann::json(0.2499)), "25.0 %");
  EXPECT_EQ(FormatPercent(nlohmann::json(nullptr)), "n/a");
}

TEST(NumberFormatTest, NumbersAreScaledThenFormatted) {
  EXPECT_EQ(FormatNumber(0.0123, "%.1f cm", 100.0), "1.2 cm");
  EXPECT_EQ(FormatNumber(2.5, "%.2f"), "2.50");
  EXPECT_EQ(FormatNumber(-kInf, "%.2f"), "n/a");
  EXPECT_EQ(FormatNumber(nlohmann::json("text"), "%.2f"), "n/a");
  EXPECT_EQ(FormatNumber(nlohmann::json(3), "%.0f s"), "3 s");
}

}  // namespace
}  // namespace skyshield::report
