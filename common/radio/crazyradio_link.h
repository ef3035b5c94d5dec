#pragma once

// The host's end of `radio://N/CH/RATE/ADDRESS` over a Crazyradio PA or Crazyradio 2.0 (in its Crazyradio PA
// compatible mode), through libusb-1.0. The protocol (vendor requests, the reply byte, the polling loop,
// safelink) and its sources are in crazyradio_protocol.h; this file moves those bytes over USB.
//
// Opening (cflib/drivers/crazyradio.py, radiodriver.py at crazyflie-lib-python 0417fba): the dongles are the USB
// devices 1915:7777 in libusb's enumeration order; N picks the N-th, a serial picks the one whose iSerialNumber
// string matches (upper-case). Then configuration 1, interface 0 claimed, firmware >= 0.4 required (cflib
// only warns below 0.4 and refuses below 0.3; below 0.4 it does not configure ARC/ARD/ack, which this link
// needs), and the vendor requests of ConfigurationRequests. cflib also resets the device on Linux before
// configuring it; this link does not (a reset re-enumerates the device and is not needed to configure it).
//
// The worker thread (cflib _RadioDriverThread): safelink handshake if the URI allows it, then one bulk
// transfer after the other: the next host packet or a null packet 0xFF, each reply classified
// (ClassifyReply): copter packets go to the receive queue (bounded; a full queue counts dropped_received),
// null-packet and empty acks do not; an unacknowledged host packet is resent (at most kMaxAttemptsPerPacket
// times, then counted in send_failures); an unacknowledged null packet is not resent if a host packet is
// waiting. Retries add up in `retries`, every transmission enters link_quality's window.
//
// Failure: LIBUSB_ERROR_NO_DEVICE, _IO, _PIPE, _OVERFLOW, _NO_MEM, _OTHER, or more than kMaxUsbTimeoutsInARow
// timed-out transfers in a row end the worker: connected() turns false, Send returns false, Receive returns
// nothing once the queue is empty. Nothing is thrown from the worker.
//
// Not tested on hardware (no Crazyradio where this was written): everything that touches libusb in this file:
// device enumeration and selection, serial matching, the claim, the control and bulk transfers and their
// timing, safelink against a real copter, a real hot-unplug, and ScanForCopters' USB part. Tested without
// hardware: the URI to settings mapping, the request bytes, reply classification, link quality, back-off,
// safelink's bits, the scan report's formatting, that opening with no dongle throws the LinkError naming the
// URI, and the worker itself over a scripted CrazyradioTransport (acks, resends, drops, downlink packets,
// the handshake, an unplug error).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "radio/crazyradio_protocol.h"
#include "radio/crtp_link.h"
#include "radio/link_uri.h"
#include "radio/packet_queue.h"

namespace skyshield::radio {

/// Timed-out transfers in a row (1000 ms each) after which the dongle counts as gone.
inline constexpr int kMaxUsbTimeoutsInARow = 3;
/// The udev rule that lets a user open the dongle (cflib docs/installation/usb_permissions.md).
inline constexpr const char* kCrazyradioUdevRule =
    "SUBSYSTEM==\"usb\", ATTRS{idVendor}==\"1915\", ATTRS{idProduct}==\"7777\", MODE=\"0664\", GROUP=\"plugdev\"";

/// True for libusb results after which the dongle cannot be used again (unplugged, broken pipe, I/O error).
/// Success, LIBUSB_ERROR_TIMEOUT and LIBUSB_ERROR_INTERRUPTED are not fatal.
bool IsFatalUsbError(int libusb_result);

/// The LinkError text for a failed libusb_open / set_configuration / claim_interface: busy (another program
/// has the dongle) or no permission (with the udev rule), else the libusb error's name.
std::string UsbOpenProblem(const char* step, int libusb_result);

/// One transmission to the dongle: the packet out on bulk endpoint 0x01, the reply in from 0x81. The USB
/// implementation lives in crazyradio_link.cc; tests give a scripted one.
class CrazyradioTransport {
 public:
  virtual ~CrazyradioTransport() = default;
  /// Sends `out` and reads the reply into `reply`. Returns a libusb result (LIBUSB_SUCCESS = 0 or an error).
  virtual int Transfer(const Packet& out, std::vector<uint8_t>* reply) = 0;
};

class CrazyradioLink : public CrtpLink {
 public:
  /// Opens and configures the dongle of `uri` and starts the worker.
  /// @throws LinkError naming the URI: "no Crazyradio (USB 1915:7777) found" (also when libusb cannot start or
  ///         the index / serial matches no dongle), busy or no permission, firmware too old, a configuration
  ///         request that fails.
  /// @throws std::invalid_argument if queue_capacity is 0.
  explicit CrazyradioLink(const RadioUri& uri, size_t queue_capacity = kDefaultQueueCapacity);
  /// The same link over `transport`, already configured (nothing is sent before the worker's handshake): the
  /// worker's logic without USB, for tests.
  /// @throws std::invalid_argument if transport is null or queue_capacity is 0.
  CrazyradioLink(std::unique_ptr<CrazyradioTransport> transport, const RadioUri& uri,
                 size_t queue_capacity = kDefaultQueueCapacity);
  ~CrazyradioLink() override;
  CrazyradioLink(const CrazyradioLink&) = delete;
  CrazyradioLink& operator=(const CrazyradioLink&) = delete;

  bool Send(const Packet& packet) override;
  std::optional<Packet> Receive(std::chrono::milliseconds timeout) override;
  LinkStatistics statistics() const override;
  bool connected() const override { return connected_.load(); }
  std::string uri() const override { return uri_; }
  void Close() override;

  /// True once the copter answered the safelink handshake.
  bool safelink_active() const { return safelink_active_.load(); }
  /// The dongle's bcdDevice (firmware version, see FormatCrazyradioFirmwareVersion).
  uint16_t bcd_device() const { return bcd_device_; }

 private:
  void Run();
  void Fail();

  const std::string uri_;
  const CrazyradioSettings settings_;
  std::unique_ptr<CrazyradioTransport> transport_;
  uint16_t bcd_device_ = 0;
  PacketQueue outgoing_;
  PacketQueue received_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{true};
  std::atomic<bool> safelink_active_{false};
  mutable std::mutex statistics_mutex_;
  LinkStatistics statistics_;
  LinkQualityWindow quality_;
  std::mutex close_mutex_;
  std::thread worker_;
};

struct ScanOptions {
  RadioAddress address = kDefaultRadioAddress;
  std::vector<DataRate> rates = {DataRate::k250K, DataRate::k1M, DataRate::k2M};  ///< cflib's order
  int first_channel = 0;   ///< 0..125
  int last_channel = kMaxRadioChannel;  ///< first_channel..125
};

/// Every Crazyradio present, and on each the channels and rates where a copter acknowledges a null packet
/// 0xFF at `options.address`, sent with ARC 1 (cflib scan_interface). A dongle that cannot be opened is listed
/// with its error. No dongle (or no libusb) gives an empty list. Blocks for the whole scan (126 channels x 3
/// rates take a few seconds per dongle). Untested here: it needs a dongle.
/// @throws std::invalid_argument if the channel range is not within 0..125 or is empty, or rates is empty.
std::vector<RadioScan> ScanForCopters(const ScanOptions& options = {});

}  // namespace skyshield::radio
