// UDP on 127.0.0.1 with ephemeral ports only: the wire format (one packet per datagram, nothing else), both ends,
// malformed datagrams, full queues.

#include "radio/udp_link.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <thread>

#include "radio/crtp_link.h"
#include "radio/link_uri.h"

namespace skyshield::radio {
namespace {

using std::chrono::milliseconds;

constexpr milliseconds kPatience{5000};  // only ever waited in full when a test fails

/// Polls `condition` until it holds or kPatience passes.
bool WaitFor(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return condition();
}

UdpUri Loopback(uint16_t port) { return ParseUdpUri("udp://127.0.0.1:" + std::to_string(port)); }

/// A plain UDP socket on 127.0.0.1 with an ephemeral port, for the other end of a test.
class RawSocket {
 public:
  RawSocket() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    local.sin_port = 0;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0) {
      throw std::runtime_error("test socket");
    }
    socklen_t length = sizeof(local);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length);
    port_ = ntohs(local.sin_port);
  }
  ~RawSocket() { ::close(fd_); }
  uint16_t port() const { return port_; }

  void SendTo(uint16_t port, const Packet& bytes) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  }

  /// The next datagram and its sender's port, or nullopt after kPatience.
  std::optional<std::pair<Packet, uint16_t>> Receive() {
    pollfd descriptor{fd_, POLLIN, 0};
    if (poll(&descriptor, 1, static_cast<int>(kPatience.count())) <= 0) return std::nullopt;
    uint8_t buffer[256];
    sockaddr_in from{};
    socklen_t length = sizeof(from);
    const ssize_t n = ::recvfrom(fd_, buffer, sizeof(buffer), 0, reinterpret_cast<sockaddr*>(&from), &length);
    if (n < 0) return std::nullopt;
    return std::make_pair(Packet(buffer, buffer + n), ntohs(from.sin_port));
  }

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
};

TEST(UdpLink, RoundTripThroughTheCopterPort) {
  UdpCopterPort copter("127.0.0.1", 0);
  ASSERT_NE(copter.bound_port(), 0);
  EXPECT_FALSE(copter.host_known());
  EXPECT_FALSE(copter.Send({0x30}));  // nobody to answer yet

  UdpLink host(Loopback(copter.bound_port()));
  EXPECT_TRUE(host.connected());
  EXPECT_EQ(host.uri(), "udp://127.0.0.1:" + std::to_string(copter.bound_port()));
  const Packet setpoint = {0x3C, 0x00, 0x00, 0x80, 0x3F, 0x10, 0x27};
  ASSERT_TRUE(host.Send(setpoint));
  EXPECT_EQ(copter.Receive(kPatience), setpoint);
  EXPECT_TRUE(copter.host_known());

  const Packet reply = {0x52, 0x01, 0x02, 0x03};
  ASSERT_TRUE(copter.Send(reply));
  EXPECT_EQ(host.Receive(kPatience), reply);

  const LinkStatistics statistics = host.statistics();
  EXPECT_EQ(statistics.packets_sent, 1u);
  EXPECT_EQ(statistics.packets_received, 1u);
  EXPECT_EQ(statistics.malformed, 0u);
  EXPECT_DOUBLE_EQ(statistics.link_quality, 1.0);
  EXPECT_EQ(copter.statistics().packets_received, 1u);
  EXPECT_EQ(copter.statistics().packets_sent, 1u);
  EXPECT_EQ(copter.statistics().send_failures, 1u);  // the Send before any host
}

TEST(UdpLink, WireFormatIsThePacketAloneWithNoHandshake) {
  // cflib udpdriver.py (0417fba): a datagram is [header][payload], nothing at connect, no checksum byte.
  RawSocket copter;
  UdpLink host(Loopback(copter.port()));
  const Packet packet = {0x3C, 0x01, 0x02};
  ASSERT_TRUE(host.Send(packet));
  const auto first = copter.Receive();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->first, packet);  // the first datagram is the packet itself: no connect message before it
  EXPECT_EQ(first->second, host.local_port());
  ASSERT_TRUE(host.Send({0xFF}));
  EXPECT_EQ(copter.Receive()->first, (Packet{0xFF}));
}

TEST(UdpLink, MalformedDatagramsAreCountedNotQueued) {
  RawSocket copter;
  UdpLink host(Loopback(copter.port()));
  ASSERT_TRUE(host.Send({0xFF}));  // lets the raw socket learn the link's port
  ASSERT_TRUE(copter.Receive().has_value());
  copter.SendTo(host.local_port(), {});             // empty
  copter.SendTo(host.local_port(), Packet(32, 0xAA));  // one byte over a CRTP packet
  copter.SendTo(host.local_port(), Packet(200, 0x55));
  copter.SendTo(host.local_port(), Packet(31, 0x01));  // the largest valid packet
  EXPECT_EQ(host.Receive(kPatience), Packet(31, 0x01));
  EXPECT_TRUE(WaitFor([&] { return host.statistics().malformed == 3; }));
  EXPECT_EQ(host.statistics().packets_received, 1u);
}

TEST(UdpLink, DatagramsFromOtherAddressesAreNotRead) {
  // The link connect()s its socket (as cflib does), so the kernel filters other senders.
  RawSocket copter;
  RawSocket stranger;
  UdpLink host(Loopback(copter.port()));
  stranger.SendTo(host.local_port(), {0x52, 0x09});
  copter.SendTo(host.local_port(), {0x52, 0x01});
  EXPECT_EQ(host.Receive(kPatience), (Packet{0x52, 0x01}));
  EXPECT_EQ(host.statistics().packets_received, 1u);
}

TEST(UdpLink, FullQueueCountsDrops) {
  RawSocket copter;
  UdpLink host(Loopback(copter.port()), 2);
  for (uint8_t i = 0; i < 5; ++i) copter.SendTo(host.local_port(), {0x52, i});
  EXPECT_TRUE(WaitFor([&] { return host.statistics().dropped_received == 3; }));
  EXPECT_EQ(host.Receive(kPatience), (Packet{0x52, 0}));
  EXPECT_EQ(host.Receive(kPatience), (Packet{0x52, 1}));
  EXPECT_FALSE(host.Receive(milliseconds(0)).has_value());
}

TEST(UdpLink, SendRefusesMalformedPacketsAndAfterClose) {
  RawSocket copter;
  UdpLink host(Loopback(copter.port()));
  EXPECT_FALSE(host.Send({}));
  EXPECT_FALSE(host.Send(Packet(32, 0)));
  EXPECT_TRUE(host.Send(Packet(31, 0)));
  host.Close();
  host.Close();  // idempotent
  EXPECT_FALSE(host.connected());
  EXPECT_FALSE(host.Send({0xFF}));
  EXPECT_FALSE(host.Receive(milliseconds(0)).has_value());
}

TEST(UdpCopterPort, AnswersTheFirstHostAndIgnoresOthers) {
  UdpCopterPort copter("localhost", 0);
  RawSocket first;
  RawSocket second;
  first.SendTo(copter.bound_port(), {0x3C, 0x01});
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0x3C, 0x01}));
  second.SendTo(copter.bound_port(), {0x3C, 0x02});
  first.SendTo(copter.bound_port(), {0x3C, 0x03});
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0x3C, 0x03}));
  EXPECT_EQ(copter.statistics().from_other_hosts, 1u);
  ASSERT_TRUE(copter.Send({0x52, 0x07}));
  const auto answer = first.Receive();
  ASSERT_TRUE(answer.has_value());
  EXPECT_EQ(answer->first, (Packet{0x52, 0x07}));
  EXPECT_EQ(answer->second, copter.bound_port());
}

TEST(UdpCopterPort, ANewHostTakesOverOnceTheFirstFellSilent) {
  UdpCopterPort copter("127.0.0.1", 0);
  RawSocket first;
  RawSocket second;
  first.SendTo(copter.bound_port(), {0x3C, 0x01});
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0x3C, 0x01}));
  // Longer than kHostSilence without a datagram from the first host (a host that reconnected).
  std::this_thread::sleep_for(UdpCopterPort::kHostSilence + milliseconds(200));
  second.SendTo(copter.bound_port(), {0x3C, 0x02});
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0x3C, 0x02}));
  EXPECT_EQ(copter.statistics().host_changes, 1u);
  ASSERT_TRUE(copter.Send({0x52, 0x07}));
  const auto answer = second.Receive();
  ASSERT_TRUE(answer.has_value());
  EXPECT_EQ(answer->first, (Packet{0x52, 0x07}));
  // Now the first one is the other sender, and ignored while the second is heard.
  first.SendTo(copter.bound_port(), {0x3C, 0x03});
  second.SendTo(copter.bound_port(), {0x3C, 0x04});
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0x3C, 0x04}));
  EXPECT_EQ(copter.statistics().from_other_hosts, 1u);
}

TEST(UdpCopterPort, MalformedDatagramsAreCountedAndDoNotPickTheHost) {
  UdpCopterPort copter("127.0.0.1", 0);
  RawSocket host;
  host.SendTo(copter.bound_port(), {});
  host.SendTo(copter.bound_port(), Packet(40, 0x01));
  EXPECT_TRUE(WaitFor([&] { return copter.statistics().malformed == 2; }));
  EXPECT_FALSE(copter.host_known());
  EXPECT_FALSE(copter.Receive(milliseconds(0)).has_value());
}

TEST(UdpCopterPort, Preconditions) {
  EXPECT_THROW(UdpCopterPort("example.com", 0), std::invalid_argument);
  EXPECT_THROW(UdpCopterPort("127.0.0.1", 0, 0), std::invalid_argument);
  UdpCopterPort taken("127.0.0.1", 0);
  try {
    UdpCopterPort again("127.0.0.1", taken.bound_port());
    ADD_FAILURE() << "bound a port in use";
  } catch (const LinkError& error) {
    EXPECT_EQ(error.uri(), "udp://127.0.0.1:" + std::to_string(taken.bound_port()));
    EXPECT_NE(std::string(error.what()).find("cannot bind"), std::string::npos);
  }
}

TEST(UdpLink, DestructorsJoinWhileIdle) {
  for (int i = 0; i < 5; ++i) {
    UdpCopterPort copter("127.0.0.1", 0);
    UdpLink host(Loopback(copter.bound_port()));
  }
  SUCCEED();
}

TEST(OpenLink, UdpAndBadUris) {
  UdpCopterPort copter("127.0.0.1", 0);
  std::unique_ptr<CrtpLink> link = OpenLink("udp://localhost:" + std::to_string(copter.bound_port()));
  ASSERT_TRUE(link);
  EXPECT_EQ(link->uri(), "udp://localhost:" + std::to_string(copter.bound_port()));
  ASSERT_TRUE(link->Send({0xFD}));
  EXPECT_EQ(copter.Receive(kPatience), (Packet{0xFD}));
  EXPECT_THROW(OpenLink("udp://127.0.0.1:0"), LinkError);
  EXPECT_THROW(OpenLink("tcp://127.0.0.1:1"), LinkError);
}

}  // namespace
}  // namespace skyshield::radio
