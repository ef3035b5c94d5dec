// Rendering of `skyshield top`: plain blocks carry the figures and no escape codes; the terminal view clears
// the screen first; stale health is marked.
#include "skyshield/top_view.h"

#include <gtest/gtest.h>

namespace skyshield::cli {
namespace {

constexpr int64_t kT0 = 1700000000000000000;
constexpr int64_t kMs = 1000000;

TopSnapshot Snapshot() {
  TopModel model(kT0);
  for (int i = 0; i < 50; ++i) {
    loop::StateSample s;
    s.drone_id = "cf1";
    s.seq = static_cast<uint64_t>(i);
    s.stamp_ns = kT0;
    model.Add(s, kT0 + 2 * kMs);
    loop::CommandSample c;
    c.drone_id = "cf1";
    c.state_seq = s.seq;
    c.stamp_ns = kT0;
    c.safe = i % 4 != 0;
    c.source = c.safe ? loop::CommandSource::kPolicy : loop::CommandSource::kBackup;
    c.reason = c.safe ? "safe" : "obstacle";
    model.Add(c, kT0 + 3 * kMs);
  }
  loop::HealthSample h;
  h.report.service = "safety_verifier";
  h.report.drone_id = "cf1";
  h.report.status = loop::HealthStatus::kOk;
  h.report.processed = 50;
  h.report.detail = "safe=38 replaced=12";
  h.stamp_ns = kT0;
  model.Add(h, kT0 + kMs);
  return model.TakeSnapshot(kT0 + 1000 * kMs);
}

TEST(TopViewTest, PlainBlockCarriesTheFigures) {
  const std::string text = RenderTopSnapshot(Snapshot(), TopViewOptions{false, "domain 7", 3.0});
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  EXPECT_NE(text.find("2023-11-14 22:13:21Z"), std::string::npos) << text;
  EXPECT_NE(text.find("domain 7"), std::string::npos);
  EXPECT_NE(text.find("drone cf1  state seq 49"), std::string::npos) << text;
  EXPECT_NE(text.find("state                    50.0       2.000       2.000        50"), std::string::npos) << text;
  EXPECT_NE(text.find("safe 74.0%, replaced 26.0% (backup 13, policy 37)"), std::string::npos) << text;
  EXPECT_NE(text.find("reasons obstacle 13, safe 37"), std::string::npos) << text;
  EXPECT_NE(text.find("safety_verifier"), std::string::npos);
  EXPECT_NE(text.find("OK"), std::string::npos);
  EXPECT_NE(text.find("safe=38 replaced=12"), std::string::npos);
  EXPECT_EQ(text.find("stale"), std::string::npos);
}

TEST(TopViewTest, TerminalViewClearsTheScreenFirst) {
  const std::string text = RenderTopSnapshot(Snapshot(), TopViewOptions{true, "", 3.0});
  EXPECT_EQ(text.rfind("\x1b[H\x1b[2J", 0), 0u);
}

TEST(TopViewTest, OldHealthIsMarkedStale) {
  const std::string text = RenderTopSnapshot(Snapshot(), TopViewOptions{false, "", 0.5});
  EXPECT_NE(text.find("(stale)"), std::string::npos) << text;
}

TEST(TopViewTest, EmptySnapshotSaysSo) {
  TopModel model(kT0);
  const std::string text = RenderTopSnapshot(model.TakeSnapshot(kT0 + 1000 * kMs), TopViewOptions{});
  EXPECT_NE(text.find("no samples yet"), std::string::npos) << text;
}

}  // namespace
}  // namespace skyshield::cli
