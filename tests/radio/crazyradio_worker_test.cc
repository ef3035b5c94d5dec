// The Crazyradio link's worker over a scripted transport standing in for the dongle and the copter: what it
// sends, resends and drops, what it hands to the host, the safelink handshake and an unplug. The USB layer
// itself is not exercised here (no dongle).

#include <libusb.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "radio/crazyradio_link.h"

namespace skyshield::radio {
namespace {

using std::chrono::milliseconds;

constexpr milliseconds kPatience{5000};  // only ever waited in full when a test fails
const Packet kHandshake = {0xFF, 0x05, 0x01};

bool WaitFor(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return condition();
}

/// What the scripted dongle and copter do; shared with the test, which reads and steers it.
struct Script {
  std::mutex mutex;
  std::vector<Packet> sent;                 // every transfer's OUT bytes
  std::deque<Packet> downlink;              // the copter's packets, one per acked transfer
  std::deque<std::vector<uint8_t>> replies; // raw replies used first, whatever is sent
  bool unplugged = false;
  bool echo_handshake = false;
  bool nack_host_packets = false;           // never acknowledge a non-null packet
  int nacks_before_ack = 0;                 // for the next non-null packets

  size_t CountSent(const std::function<bool(const Packet&)>& predicate) {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<size_t>(std::count_if(sent.begin(), sent.end(), predicate));
  }
};

class ScriptedRadio : public CrazyradioTransport {
 public:
  explicit ScriptedRadio(std::shared_ptr<Script> script) : script_(std::move(script)) {}
  int Transfer(const Packet& out, std::vector<uint8_t>* reply) override {
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // about one radio round trip
    std::lock_guard<std::mutex> lock(script_->mutex);
    script_->sent.push_back(out);
    if (script_->unplugged) return LIBUSB_ERROR_NO_DEVICE;
    if (!script_->replies.empty()) {
      *reply = script_->replies.front();
      script_->replies.pop_front();
      return LIBUSB_SUCCESS;
    }
    if (out == kHandshake) {
      *reply = script_->echo_handshake ? std::vector<uint8_t>{0x01, 0xFF, 0x05, 0x01} : std::vector<uint8_t>{0x01};
      return LIBUSB_SUCCESS;
    }
    const bool null_packet = (out[0] & 0xF3) == 0xF3;
    if (!null_packet && (script_->nack_host_packets || script_->nacks_before_ack > 0)) {
      if (script_->nacks_before_ack > 0) --script_->nacks_before_ack;
      *reply = {0x00};
      return LIBUSB_SUCCESS;
    }
    *reply = {0x01};
    if (!script_->downlink.empty()) {
      reply->insert(reply->end(), script_->downlink.front().begin(), script_->downlink.front().end());
      script_->downlink.pop_front();
    }
    return LIBUSB_SUCCESS;
  }

 private:
  std::shared_ptr<Script> script_;
};

std::unique_ptr<CrazyradioLink> MakeLink(const std::shared_ptr<Script>& script, const std::string& uri,
                                         size_t capacity = kDefaultQueueCapacity) {
  return std::make_unique<CrazyradioLink>(std::make_unique<ScriptedRadio>(script), ParseRadioUri(uri), capacity);
}

TEST(CrazyradioWorker, PollsSendsAndDeliversCopterPackets) {
  auto script = std::make_shared<Script>();
  script->downlink = {{0x52, 0x01}, {0xF3, 0x01, 0x40}, {0x52, 0x02}};  // the middle one is a null packet
  auto link = MakeLink(script, "radio://0/80/2M?safelink=0");
  EXPECT_EQ(link->uri(), "radio://0/80/2M/E7E7E7E7E7?safelink=0");
  EXPECT_TRUE(link->connected());
  ASSERT_TRUE(link->Send({0x3C, 0x09}));
  EXPECT_EQ(link->Receive(kPatience), (Packet{0x52, 0x01}));
  EXPECT_EQ(link->Receive(kPatience), (Packet{0x52, 0x02}));
  EXPECT_TRUE(WaitFor([&] { return link->statistics().packets_sent == 1; }));
  EXPECT_EQ(script->CountSent([](const Packet& p) { return p == Packet{0x3C, 0x09}; }), 1u);
  EXPECT_EQ(script->CountSent([](const Packet& p) { return p == kHandshake; }), 0u);  // safelink=0
  {
    std::lock_guard<std::mutex> lock(script->mutex);
    EXPECT_EQ(script->sent.front(), (Packet{0xFF}));  // polling starts with a null packet
  }
  const LinkStatistics statistics = link->statistics();
  EXPECT_EQ(statistics.packets_received, 2u);
  EXPECT_GT(statistics.null_polls, 0u);
  EXPECT_EQ(statistics.send_failures, 0u);
  EXPECT_EQ(statistics.retries, 0u);
  EXPECT_DOUBLE_EQ(statistics.link_quality, 1.0);
  EXPECT_FALSE(link->Receive(milliseconds(0)).has_value());  // the null packet was not handed on
  EXPECT_FALSE(link->Send({}));
  EXPECT_FALSE(link->Send(Packet(32, 0)));
}

TEST(CrazyradioWorker, ResendsAPacketUntilAcknowledged) {
  auto script = std::make_shared<Script>();
  script->nacks_before_ack = 2;
  auto link = MakeLink(script, "radio://0/80/2M?safelink=0");
  ASSERT_TRUE(link->Send({0x3C, 0x05}));
  EXPECT_TRUE(WaitFor([&] { return link->statistics().packets_sent == 1; }));
  EXPECT_EQ(script->CountSent([](const Packet& p) { return p == Packet{0x3C, 0x05}; }), 3u);
  const LinkStatistics statistics = link->statistics();
  EXPECT_EQ(statistics.retries, 6u);  // two status-0 replies count ARC (3) retries each, as in cflib
  EXPECT_LT(statistics.link_quality, 1.0);
  EXPECT_EQ(statistics.send_failures, 0u);
}

TEST(CrazyradioWorker, DropsAPacketNeverAcknowledgedAndGoesOn) {
  auto script = std::make_shared<Script>();
  script->nack_host_packets = true;
  auto link = MakeLink(script, "radio://0/80/2M?safelink=0");
  ASSERT_TRUE(link->Send({0x3C, 0x01}));
  EXPECT_TRUE(WaitFor([&] { return link->statistics().send_failures == 1; }));
  EXPECT_EQ(script->CountSent([](const Packet& p) { return p == Packet{0x3C, 0x01}; }),
            static_cast<size_t>(kMaxAttemptsPerPacket));
  {
    std::lock_guard<std::mutex> lock(script->mutex);
    script->nack_host_packets = false;
  }
  ASSERT_TRUE(link->Send({0x3C, 0x02}));
  EXPECT_TRUE(WaitFor([&] { return link->statistics().packets_sent == 1; }));
  EXPECT_TRUE(link->connected());  // a silent copter is not a failed link
}

TEST(CrazyradioWorker, UnplugEndsTheLinkWithoutThrowing) {
  auto script = std::make_shared<Script>();
  auto link = MakeLink(script, "radio://0/80/2M?safelink=0");
  EXPECT_TRUE(WaitFor([&] { return link->statistics().null_polls > 0; }));
  {
    std::lock_guard<std::mutex> lock(script->mutex);
    script->unplugged = true;
  }
  EXPECT_TRUE(WaitFor([&] { return !link->connected(); }));
  EXPECT_FALSE(link->Send({0x3C, 0x01}));
  EXPECT_FALSE(link->Receive(kPatience).has_value());  // returns at once: the queue is closed
  link->Close();
  link->Close();
}

TEST(CrazyradioWorker, SafelinkHandshakeAndToggleBits) {
  auto script = std::make_shared<Script>();
  script->echo_handshake = true;
  auto link = MakeLink(script, "radio://0/80/2M");
  EXPECT_TRUE(WaitFor([&] { return link->safelink_active(); }));
  ASSERT_TRUE(link->Send({0x3C, 0x07}));
  EXPECT_TRUE(WaitFor([&] { return link->statistics().packets_sent == 1; }));
  link->Close();
  std::lock_guard<std::mutex> lock(script->mutex);
  ASSERT_GE(script->sent.size(), 3u);
  EXPECT_EQ(script->sent[0], kHandshake);
  // Every transfer after the handshake is acked, so the up bit (3) alternates and the down bit (2) stays 0
  // (no downlink payload).
  for (size_t i = 1; i < script->sent.size(); ++i) {
    EXPECT_EQ(script->sent[i][0] & 0x08, (i - 1) % 2 == 0 ? 0x00 : 0x08) << i;
    EXPECT_EQ(script->sent[i][0] & 0x04, 0x00) << i;
  }
  const size_t host_packets = static_cast<size_t>(std::count_if(script->sent.begin(), script->sent.end(), [](const Packet& p) {
    return p.size() == 2 && (p[0] & 0xF3) == 0x30 && p[1] == 0x07;
  }));
  EXPECT_EQ(host_packets, 1u);
}

TEST(CrazyradioWorker, NoSafelinkWhenTheCopterDoesNotEcho) {
  auto script = std::make_shared<Script>();
  auto link = MakeLink(script, "radio://0/80/2M");
  EXPECT_TRUE(WaitFor([&] { return link->statistics().null_polls > 0; }));
  EXPECT_FALSE(link->safelink_active());
  EXPECT_EQ(script->CountSent([](const Packet& p) { return p == kHandshake; }),
            static_cast<size_t>(kSafelinkHandshakeAttempts));
}

TEST(CrazyradioWorker, MalformedRepliesAndAFullQueueAreCounted) {
  auto script = std::make_shared<Script>();
  script->replies = {{}, std::vector<uint8_t>(40, 0x01)};  // no status byte; an ack payload over 32 bytes
  script->downlink = {{0x52, 1}, {0x52, 2}, {0x52, 3}, {0x52, 4}, {0x52, 5}};
  auto link = MakeLink(script, "radio://0/80/2M?safelink=0", 2);
  EXPECT_TRUE(WaitFor([&] { return link->statistics().dropped_received == 3; }));
  EXPECT_EQ(link->statistics().malformed, 2u);
  EXPECT_EQ(link->Receive(kPatience), (Packet{0x52, 1}));
  EXPECT_EQ(link->Receive(kPatience), (Packet{0x52, 2}));
  EXPECT_TRUE(link->connected());
}

TEST(CrazyradioWorker, Preconditions) {
  EXPECT_THROW(CrazyradioLink(nullptr, ParseRadioUri("radio://0/80/2M")), std::invalid_argument);
  EXPECT_THROW(CrazyradioLink(std::make_unique<ScriptedRadio>(std::make_shared<Script>()), ParseRadioUri("radio://0/80/2M"), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::radio
