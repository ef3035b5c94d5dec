// udp_link.h documents the contract and the sources relied on.

#include "radio/udp_link.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace skyshield::radio {
namespace {

/// How often the receive threads look at their stop flag.
constexpr int kPollPeriodMs = 20;
/// Larger than any CRTP packet, so that an oversized datagram is seen as such (with MSG_TRUNC, recv returns
/// the datagram's real length anyway).
constexpr size_t kReceiveBufferSize = 64;

std::string ErrnoText(int error) { return std::string(std::strerror(error)); }

sockaddr_in MakeAddress(uint32_t address_network_order, uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = address_network_order;
  address.sin_port = htons(port);
  return address;
}

uint16_t LocalPort(int socket) {
  sockaddr_in local{};
  socklen_t length = sizeof(local);
  if (getsockname(socket, reinterpret_cast<sockaddr*>(&local), &length) != 0) return 0;
  return ntohs(local.sin_port);
}

/// A UDP socket connected to (the host's end) or bound at (the copter's end) address:port.
/// @throws LinkError naming `uri` if it cannot be created, connected or bound.
int OpenUdpSocket(const std::string& uri, uint32_t address_network_order, uint16_t port, bool bind_here) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw LinkError(uri, "cannot create a UDP socket: " + ErrnoText(errno));
  const sockaddr_in at = MakeAddress(address_network_order, port);
  const int result = bind_here ? ::bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof(at))
                               : ::connect(fd, reinterpret_cast<const sockaddr*>(&at), sizeof(at));
  if (result != 0) {
    const int error = errno;
    ::close(fd);
    throw LinkError(uri, std::string(bind_here ? "cannot bind" : "cannot connect") + " the UDP socket: " + ErrnoText(error));
  }
  return fd;
}

/// Waits up to kPollPeriodMs for a datagram; true if one can be read.
bool WaitReadable(int socket) {
  pollfd descriptor{socket, POLLIN, 0};
  return poll(&descriptor, 1, kPollPeriodMs) > 0 && (descriptor.revents & POLLIN) != 0;
}

}  // namespace

// ---- UdpLink ----

UdpLink::UdpLink(const UdpUri& uri, size_t queue_capacity) : uri_(FormatUdpUri(uri)), received_(queue_capacity) {
  in_addr address{};
  if (inet_pton(AF_INET, uri.ipv4.c_str(), &address) != 1) throw LinkError(uri_, "not an IPv4 address: " + uri.ipv4);
  socket_ = OpenUdpSocket(uri_, address.s_addr, uri.port, false);
  local_port_ = LocalPort(socket_);
  receiver_ = std::thread([this] { ReceiveLoop(); });
}

UdpLink::~UdpLink() { Close(); }

void UdpLink::Close() {
  stop_ = true;
  connected_ = false;
  received_.Close();
  if (receiver_.joinable()) receiver_.join();
  std::lock_guard<std::mutex> lock(socket_mutex_);
  if (socket_ >= 0) {
    ::close(socket_);
    socket_ = -1;
  }
}

bool UdpLink::Send(const Packet& packet) {
  std::lock_guard<std::mutex> lock(socket_mutex_);
  if (!connected_.load() || socket_ < 0 || !IsWellFormedPacket(packet)) return false;
  const ssize_t sent = ::send(socket_, packet.data(), packet.size(), MSG_NOSIGNAL);
  if (sent != static_cast<ssize_t>(packet.size())) {
    // ECONNREFUSED: an earlier datagram met a closed port (the copter is not up yet); the link stays usable.
    ++send_failures_;
    return false;
  }
  ++packets_sent_;
  return true;
}

std::optional<Packet> UdpLink::Receive(std::chrono::milliseconds timeout) {
  std::optional<Packet> packet = received_.Pop(timeout);
  if (packet) ++packets_received_;
  return packet;
}

LinkStatistics UdpLink::statistics() const {
  LinkStatistics statistics;
  statistics.packets_sent = packets_sent_.load();
  statistics.packets_received = packets_received_.load();
  statistics.send_failures = send_failures_.load();
  statistics.dropped_received = dropped_received_.load();
  statistics.malformed = malformed_.load();
  statistics.link_quality = 1.0;
  return statistics;
}

void UdpLink::ReceiveLoop() {
  uint8_t buffer[kReceiveBufferSize];
  while (!stop_.load()) {
    if (!WaitReadable(socket_)) continue;
    const ssize_t length = ::recv(socket_, buffer, sizeof(buffer), MSG_TRUNC | MSG_DONTWAIT);
    if (length < 0) {
      const int error = errno;
      // ECONNREFUSED reports an ICMP "port unreachable" for an earlier send: nobody listens yet. Not fatal.
      if (error == EAGAIN || error == EWOULDBLOCK || error == EINTR || error == ECONNREFUSED) continue;
      connected_ = false;
      received_.Close();
      return;
    }
    if (length == 0 || static_cast<size_t>(length) > sizeof(buffer)) {
      ++malformed_;
      continue;
    }
    Packet packet(buffer, buffer + length);
    if (!IsWellFormedPacket(packet)) {
      ++malformed_;
      continue;
    }
    if (!received_.Push(std::move(packet))) ++dropped_received_;
  }
}

// ---- UdpCopterPort ----

UdpCopterPort::UdpCopterPort(const std::string& host, uint16_t port, size_t queue_capacity)
    : received_(queue_capacity) {
  const std::string ipv4 = host == "localhost" ? "127.0.0.1" : host;
  in_addr address{};
  if (inet_pton(AF_INET, ipv4.c_str(), &address) != 1) {
    throw std::invalid_argument("UdpCopterPort: host \"" + host + "\" is not an IPv4 address or localhost");
  }
  const std::string uri = "udp://" + host + ":" + std::to_string(port);
  socket_ = OpenUdpSocket(uri, address.s_addr, port, true);
  bound_port_ = LocalPort(socket_);
  receiver_ = std::thread([this] { ReceiveLoop(); });
}

UdpCopterPort::~UdpCopterPort() { Close(); }

void UdpCopterPort::Close() {
  stop_ = true;
  received_.Close();
  if (receiver_.joinable()) receiver_.join();
  std::lock_guard<std::mutex> lock(socket_mutex_);
  if (socket_ >= 0) {
    ::close(socket_);
    socket_ = -1;
  }
}

std::optional<Packet> UdpCopterPort::Receive(std::chrono::milliseconds timeout) {
  std::optional<Packet> packet = received_.Pop(timeout);
  if (packet) ++packets_received_;
  return packet;
}

bool UdpCopterPort::Send(const Packet& packet) {
  std::lock_guard<std::mutex> lock(socket_mutex_);
  if (socket_ < 0 || stop_.load() || !host_known_.load() || !IsWellFormedPacket(packet)) {
    ++send_failures_;
    return false;
  }
  const uint64_t current = host_.load();
  sockaddr_in host{};
  host.sin_family = AF_INET;
  host.sin_addr.s_addr = static_cast<uint32_t>(current >> 32);
  host.sin_port = static_cast<uint16_t>(current & 0xFFFF);
  const ssize_t sent = ::sendto(socket_, packet.data(), packet.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&host), sizeof(host));
  if (sent != static_cast<ssize_t>(packet.size())) {
    ++send_failures_;
    return false;
  }
  ++packets_sent_;
  return true;
}

UdpCopterPortStatistics UdpCopterPort::statistics() const {
  UdpCopterPortStatistics statistics;
  statistics.packets_received = packets_received_.load();
  statistics.packets_sent = packets_sent_.load();
  statistics.send_failures = send_failures_.load();
  statistics.dropped_received = dropped_received_.load();
  statistics.malformed = malformed_.load();
  statistics.from_other_hosts = from_other_hosts_.load();
  statistics.host_changes = host_changes_.load();
  return statistics;
}

void UdpCopterPort::ReceiveLoop() {
  uint8_t buffer[kReceiveBufferSize];
  while (!stop_.load()) {
    if (!WaitReadable(socket_)) continue;
    sockaddr_in from{};
    socklen_t from_length = sizeof(from);
    const ssize_t length = ::recvfrom(socket_, buffer, sizeof(buffer), MSG_TRUNC | MSG_DONTWAIT,
                                      reinterpret_cast<sockaddr*>(&from), &from_length);
    if (length < 0) continue;  // EAGAIN, EINTR, or an ICMP error from an earlier answer: keep listening
    const uint64_t sender = (static_cast<uint64_t>(from.sin_addr.s_addr) << 32) | from.sin_port;
    const auto now = std::chrono::steady_clock::now();
    bool new_host = !host_known_.load();
    if (!new_host && sender != host_.load()) {
      if (now - last_from_host_ < kHostSilence) {
        ++from_other_hosts_;
        continue;
      }
      new_host = true;  // the host fell silent: the new sender takes over if its datagram is well formed
    }
    if (length == 0 || static_cast<size_t>(length) > sizeof(buffer)) {
      ++malformed_;
      continue;
    }
    Packet packet(buffer, buffer + length);
    if (!IsWellFormedPacket(packet)) {
      ++malformed_;
      continue;
    }
    if (new_host) {
      if (host_known_.load()) ++host_changes_;
      host_.store(sender);
      host_known_ = true;
    }
    last_from_host_ = now;
    if (!received_.Push(std::move(packet))) ++dropped_received_;
  }
}

}  // namespace skyshield::radio
