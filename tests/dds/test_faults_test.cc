// The chaos test's fault hook (dds/test_faults.h): the delay variable's parsing, and the delay itself bounded.
#include <chrono>

#include <gtest/gtest.h>

#include "dds/test_faults.h"
#include "util/input_error.h"

namespace skyshield::dds {
namespace {

TEST(TestFaults, ParsesWholeMillisecondsInRange) {
  EXPECT_EQ(ParseFaultDelayMs("0"), 0);
  EXPECT_EQ(ParseFaultDelayMs("5"), 5);
  EXPECT_EQ(ParseFaultDelayMs("1000"), 1000);
  EXPECT_EQ(ParseFaultDelayMs("0007"), 7);
}

TEST(TestFaults, RefusesAnythingElseNamingTheVariable) {
  for (const char* bad : {"", "-1", "+3", "1001", "5ms", "2.5", " 5", "abc", "99999", "10000"}) {
    try {
      ParseFaultDelayMs(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const util::InputError& e) {
      EXPECT_EQ(e.field(), kFaultDelayVariable) << bad;
      EXPECT_NE(std::string(e.what()).find("0..1000"), std::string::npos) << e.what();
    }
  }
}

TEST(TestFaults, OffByDefaultAndWhenZero) {
  EXPECT_EQ(FaultDelayMaxMs(), 0);
  const auto started = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) DelaySampleForTest();
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::milliseconds(50));
}

TEST(TestFaults, DelaysEachSampleAtMostTheMaximum) {
  SetFaultDelayMaxMs(4);
  std::chrono::steady_clock::duration longest{0}, total{0};
  const int calls = 50;
  for (int i = 0; i < calls; ++i) {
    const auto started = std::chrono::steady_clock::now();
    DelaySampleForTest();
    const auto took = std::chrono::steady_clock::now() - started;
    longest = std::max(longest, took);
    total += took;
  }
  SetFaultDelayMaxMs(0);
  // Uniform 0..4 ms: about 2 ms on average; the longest bounded by 4 ms plus the scheduler's slack.
  EXPECT_GT(total, std::chrono::milliseconds(calls * 1));
  EXPECT_LT(longest, std::chrono::milliseconds(4 + 20));
  EXPECT_THROW(SetFaultDelayMaxMs(-1), std::invalid_argument);
  EXPECT_THROW(SetFaultDelayMaxMs(1001), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::dds
