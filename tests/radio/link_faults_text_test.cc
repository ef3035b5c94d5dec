// radio::ParseLinkFaults: the text of the gateway's test-only link fault hook.
#include "radio/link_faults_text.h"

#include <gtest/gtest.h>

namespace skyshield::radio {
namespace {

TEST(LinkFaultsText, ParsesEveryKey) {
  const LinkFaultsSetting s = ParseLinkFaults("loss=0.03,delay_ms=2,jitter_ms=1.5,reorder=0.02,seed=7");
  EXPECT_DOUBLE_EQ(s.faults.loss, 0.03);
  EXPECT_EQ(s.faults.delay, std::chrono::microseconds(2000));
  EXPECT_EQ(s.faults.jitter, std::chrono::microseconds(1500));
  EXPECT_DOUBLE_EQ(s.faults.reorder, 0.02);
  EXPECT_EQ(s.seed, 7u);
  const LinkFaultsSetting none = ParseLinkFaults("");
  EXPECT_DOUBLE_EQ(none.faults.loss, 0.0);
  EXPECT_EQ(none.seed, 1u);
}

TEST(LinkFaultsText, BadTextIsNamed) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"loss", "not key=value"},        {"loss=1.5", "[0, 1]"},         {"reorder=-0.1", "[0, 1]"},
      {"loss=abc", "not a finite number"}, {"loss=nan", "not a finite number"}, {"delay_ms=-1", "[0, 10000]"},
      {"jitter_ms=1e9", "[0, 10000]"},  {"loss=0.1,loss=0.2", "twice"}, {"drop=0.1", "unknown key"},
      {"seed=1.5", "whole number"},     {"loss=0.1x", "not a finite number"},
  };
  for (const auto& [text, problem] : bad) {
    try {
      ParseLinkFaults(text);
      ADD_FAILURE() << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << text << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace skyshield::radio
