// util::RunMain: the exit code of every executable from what escapes its body, with one line on stderr.
#include "util/run_main.h"

#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "util/input_error.h"

namespace skyshield::util {
namespace {

TEST(RunMainTest, ReturnsTheBodysCodeAndPrintsNothing) {
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", [] { return 0; }, err), kExitOk);
  EXPECT_EQ(RunMain("svc", [] { return 7; }, err), 7);
  EXPECT_EQ(err.str(), "");
}

TEST(RunMainTest, BadInputIsExitTwoWithTheReason) {
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", []() -> int { throw InputError("--scenario", "cannot read 'x'"); }, err), kExitBadInput);
  EXPECT_EQ(err.str(), "svc: field '--scenario': cannot read 'x'\n");
}

TEST(RunMainTest, AnyBadInputSubclassIsExitTwo) {
  // e.g. config::ScenarioSyntaxError, framed as file:line:column.
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", []() -> int { throw BadInput("a.textproto:3:7: Expected \"{\""); }, err), kExitBadInput);
  EXPECT_EQ(err.str(), "svc: a.textproto:3:7: Expected \"{\"\n");
}

TEST(RunMainTest, InvalidArgumentIsExitTwo) {
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", []() -> int { throw std::invalid_argument("unknown log level 'loud'"); }, err), kExitBadInput);
  EXPECT_EQ(err.str(), "svc: unknown log level 'loud'\n");
}

TEST(RunMainTest, RuntimeFailureIsExitOne) {
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", []() -> int { throw std::runtime_error("cannot create a DDS participant"); }, err), kExitFailure);
  EXPECT_EQ(err.str(), "svc: cannot create a DDS participant\n");
}

TEST(RunMainTest, NonStandardExceptionIsExitOne) {
  std::ostringstream err;
  EXPECT_EQ(RunMain("svc", []() -> int { throw 42; }, err), kExitFailure);
  EXPECT_EQ(err.str(), "svc: unknown exception\n");
}

}  // namespace
}  // namespace skyshield::util
