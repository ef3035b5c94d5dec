// The in-process pair and FaultyLink: order, seeded loss, delay, reordering, counts. Timing is only ever
// asserted as a lower bound (a packet never arrives before its delay), never as an upper one.

#include "radio/in_process_link.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "radio/udp_link.h"

namespace skyshield::radio {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr milliseconds kPatience{5000};  // only ever waited in full when a test fails
constexpr size_t kRoomy = 4096;         // a queue that holds a whole test stream

/// Packet i of a test stream: a console packet carrying i as two bytes.
Packet Numbered(int i) { return {0x0C, static_cast<uint8_t>(i & 0xFF), static_cast<uint8_t>(i >> 8)}; }
int NumberOf(const Packet& packet) { return packet[1] | packet[2] << 8; }

/// Sends `count` numbered packets from host to copter, then collects what arrives until `quiet` passes with
/// nothing (every packet is due well before that).
std::vector<int> HostToCopter(InProcessLink& link, int count, milliseconds quiet = milliseconds(200)) {
  for (int i = 0; i < count; ++i) EXPECT_TRUE(link.host->Send(Numbered(i)));
  std::vector<int> received;
  while (auto packet = link.copter->Receive(quiet)) received.push_back(NumberOf(*packet));
  return received;
}

int Inversions(const std::vector<int>& sequence) {
  int inversions = 0;
  for (size_t i = 1; i < sequence.size(); ++i) inversions += sequence[i] < sequence[i - 1] ? 1 : 0;
  return inversions;
}

TEST(InProcessLink, InOrderBothWaysWithoutFaults) {
  InProcessLink link = InProcessLinkPair();
  EXPECT_TRUE(link.host->connected());
  EXPECT_EQ(link.host->uri(), "inprocess:");
  std::vector<int> expected;
  for (int i = 0; i < 100; ++i) expected.push_back(i);
  EXPECT_EQ(HostToCopter(link, 100, milliseconds(20)), expected);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(link.copter->Send(Numbered(i)));
  std::vector<int> back;
  while (auto packet = link.host->Receive(milliseconds(20))) back.push_back(NumberOf(*packet));
  EXPECT_EQ(back, expected);
  const LinkStatistics statistics = link.host->statistics();
  EXPECT_EQ(statistics.packets_sent, 100u);
  EXPECT_EQ(statistics.packets_received, 100u);
  EXPECT_EQ(statistics.send_failures, 0u);
  EXPECT_EQ(statistics.dropped_received, 0u);
}

TEST(InProcessLink, LossIsAboutTheProbabilityAndSeeded) {
  LinkFaults faults;
  faults.loss = 0.3;
  InProcessLink link = InProcessLinkPair(faults, 7, kRoomy);
  const std::vector<int> received = HostToCopter(link, 2000, milliseconds(20));
  const double lost_share = 1.0 - static_cast<double>(received.size()) / 2000.0;
  EXPECT_GT(lost_share, 0.25);  // binomial sd is 1 %: 5 sd either side
  EXPECT_LT(lost_share, 0.35);
  EXPECT_EQ(Inversions(received), 0);  // loss alone keeps order
  EXPECT_EQ(link.host->statistics().packets_sent, 2000u);  // a lost packet was sent, as over the air

  InProcessLink same = InProcessLinkPair(faults, 7, kRoomy);
  EXPECT_EQ(HostToCopter(same, 2000, milliseconds(20)), received);
  InProcessLink other = InProcessLinkPair(faults, 8, kRoomy);
  EXPECT_NE(HostToCopter(other, 2000, milliseconds(20)), received);
}

TEST(InProcessLink, LossAppliesToTheCopterToHostDirectionToo) {
  LinkFaults faults;
  faults.loss = 0.3;
  InProcessLink link = InProcessLinkPair(faults, 3, kRoomy);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(link.copter->Send(Numbered(i)));
  int received = 0;
  while (link.host->Receive(milliseconds(20))) ++received;
  EXPECT_GT(received, 600);
  EXPECT_LT(received, 800);
}

TEST(InProcessLink, DelayHoldsPacketsBack) {
  // A long delay: nothing can be due right after sending, whatever the scheduler does.
  FaultyChannel slow(LinkFaults{0.0, std::chrono::seconds(3600), microseconds(0), 0.0}, 1);
  EXPECT_EQ(slow.Push(Numbered(0)), FaultyChannel::PushOutcome::kQueued);
  EXPECT_FALSE(slow.Pop(microseconds(0)).has_value());

  // A short delay: every packet arrives, in order, and never before its delay (a lower bound cannot flake).
  LinkFaults faults;
  faults.delay = milliseconds(30);
  InProcessLink link = InProcessLinkPair(faults);
  const Clock::time_point sent = Clock::now();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(link.host->Send(Numbered(i)));
  for (int i = 0; i < 10; ++i) {
    const std::optional<Packet> packet = link.copter->Receive(kPatience);
    ASSERT_TRUE(packet.has_value());
    EXPECT_EQ(NumberOf(*packet), i);
    EXPECT_GE(Clock::now() - sent, milliseconds(30));
  }
}

TEST(InProcessLink, JitterDeliversEverythingNoEarlierThanTheDelay) {
  LinkFaults faults;
  faults.delay = milliseconds(5);
  faults.jitter = milliseconds(20);
  InProcessLink link = InProcessLinkPair(faults, 5);
  const Clock::time_point sent = Clock::now();
  const std::vector<int> received = HostToCopter(link, 50);
  EXPECT_GE(Clock::now() - sent, milliseconds(5));
  EXPECT_EQ(received.size(), 50u);
}

TEST(InProcessLink, ReorderInvertsSomeAndLosesNone) {
  LinkFaults faults;
  faults.reorder = 0.3;
  InProcessLink link = InProcessLinkPair(faults, 1);
  std::vector<int> received = HostToCopter(link, 200);
  EXPECT_GE(Inversions(received), 1);
  ASSERT_EQ(received.size(), 200u);  // held packets still arrive (the last one at its hold-back deadline)
  std::sort(received.begin(), received.end());
  for (int i = 0; i < 200; ++i) EXPECT_EQ(received[static_cast<size_t>(i)], i);

  InProcessLink straight = InProcessLinkPair(LinkFaults{}, 1);
  EXPECT_EQ(Inversions(HostToCopter(straight, 200, milliseconds(20))), 0);
}

TEST(InProcessLink, ReorderMovesAHeldPacketJustBehindItsSuccessor) {
  LinkFaults faults;
  faults.reorder = 1.0;  // every packet that may be held is: 0 held, 1 releases it, 2 held, 3 releases it ...
  FaultyChannel channel(faults, 1);
  for (int i = 0; i < 6; ++i) ASSERT_EQ(channel.Push(Numbered(i)), FaultyChannel::PushOutcome::kQueued);
  std::vector<int> order;
  while (auto packet = channel.Pop(milliseconds(200))) order.push_back(NumberOf(*packet));
  EXPECT_EQ(order, (std::vector<int>{1, 0, 3, 2, 5, 4}));
  EXPECT_EQ(channel.held_back(), 3u);
}

TEST(InProcessLink, FullQueuesAreCounted) {
  InProcessLink link = InProcessLinkPair(LinkFaults{}, 1, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(link.host->Send(Numbered(i)));
  EXPECT_FALSE(link.host->Send(Numbered(4)));
  EXPECT_FALSE(link.host->Send(Numbered(5)));
  EXPECT_EQ(link.host->statistics().send_failures, 2u);
  for (int i = 0; i < 6; ++i) link.copter->Send(Numbered(i));
  EXPECT_EQ(link.host->statistics().dropped_received, 2u);
}

TEST(InProcessLink, MalformedPacketsAreRefused) {
  InProcessLink link = InProcessLinkPair();
  EXPECT_FALSE(link.host->Send({}));
  EXPECT_FALSE(link.host->Send(Packet(32, 0)));
  EXPECT_FALSE(link.copter->Send({}));
  EXPECT_EQ(link.host->statistics().packets_sent, 0u);
}

TEST(InProcessLink, CloseStopsBothEnds) {
  InProcessLink link = InProcessLinkPair();
  link.host->Close();
  link.host->Close();
  EXPECT_FALSE(link.host->connected());
  EXPECT_FALSE(link.host->Send({0xFF}));
  EXPECT_FALSE(link.copter->Send({0xFF}));
  EXPECT_FALSE(link.copter->Receive(kPatience).has_value());  // returns at once: closed
  InProcessLink copter_first = InProcessLinkPair();
  copter_first.copter.reset();
  EXPECT_TRUE(copter_first.host->Send({0xFF}));
}

TEST(LinkFaults, Preconditions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{-0.1, microseconds(0), microseconds(0), 0.0}), std::invalid_argument);
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{1.1, microseconds(0), microseconds(0), 0.0}), std::invalid_argument);
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{nan, microseconds(0), microseconds(0), 0.0}), std::invalid_argument);
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{0.0, microseconds(-1), microseconds(0), 0.0}), std::invalid_argument);
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{0.0, microseconds(0), microseconds(-1), 0.0}), std::invalid_argument);
  EXPECT_THROW(ValidateLinkFaults(LinkFaults{0.0, microseconds(0), microseconds(0), 2.0}), std::invalid_argument);
  EXPECT_NO_THROW(ValidateLinkFaults(LinkFaults{1.0, microseconds(1), microseconds(1), 1.0}));
  EXPECT_THROW(InProcessLinkPair(LinkFaults{2.0, microseconds(0), microseconds(0), 0.0}), std::invalid_argument);
  EXPECT_THROW(InProcessLinkPair(LinkFaults{}, 1, 0), std::invalid_argument);
  EXPECT_THROW(FaultyLink(nullptr, LinkFaults{}), std::invalid_argument);
}

TEST(FaultyLink, WrapsAnInProcessHostDeterministically) {
  auto run = [](uint64_t seed) {
    InProcessLink inner = InProcessLinkPair(LinkFaults{}, 1, kRoomy);
    LinkFaults faults;
    faults.loss = 0.3;
    FaultyLink link(std::move(inner.host), faults, seed, kRoomy);
    for (int i = 0; i < 300; ++i) EXPECT_TRUE(link.Send(Numbered(i)));
    std::vector<int> received;
    while (auto packet = inner.copter->Receive(milliseconds(200))) received.push_back(NumberOf(*packet));
    return received;
  };
  const std::vector<int> first = run(11);
  EXPECT_GT(first.size(), 150u);
  EXPECT_LT(first.size(), 270u);
  EXPECT_EQ(Inversions(first), 0);
  EXPECT_EQ(run(11), first);
}

TEST(FaultyLink, OverUdpWithLoss) {
  UdpCopterPort copter("127.0.0.1", 0);
  LinkFaults faults;
  faults.loss = 0.5;
  FaultyLink link(std::make_unique<UdpLink>(ParseUdpUri("udp://127.0.0.1:" + std::to_string(copter.bound_port()))),
                  faults, 3);
  EXPECT_TRUE(link.connected());
  EXPECT_EQ(link.uri(), "udp://127.0.0.1:" + std::to_string(copter.bound_port()));
  // 100 packets each way: well within the sockets' buffers, so UDP itself loses none on loopback.
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(link.Send(Numbered(i)));
  std::vector<int> received;
  while (auto packet = copter.Receive(milliseconds(300))) received.push_back(NumberOf(*packet));
  EXPECT_GT(received.size(), 25u);  // binomial(100, 0.5): 5 sd either side
  EXPECT_LT(received.size(), 75u);
  EXPECT_EQ(Inversions(received), 0);
  EXPECT_EQ(link.statistics().packets_sent, received.size());  // what the UDP link really sent

  // The way back: the copter answers, the wrapper passes on about half.
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(copter.Send(Numbered(i)));
  int back = 0;
  while (link.Receive(milliseconds(300))) ++back;
  EXPECT_GT(back, 25);
  EXPECT_LT(back, 75);
  EXPECT_EQ(link.statistics().packets_received, static_cast<uint64_t>(back));
  link.Close();
  EXPECT_FALSE(link.connected());
  EXPECT_FALSE(link.Send({0xFF}));
}

}  // namespace
}  // namespace skyshield::radio
