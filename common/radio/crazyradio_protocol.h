#pragma once

// What the Crazyradio link does, without USB: the vendor requests that configure the dongle, how one USB reply
// is read, the null-packet polling back-off, the link quality window, safelink's header bits and the scan's
// report. crazyradio_link.cc only moves these bytes over libusb.
//
// Sources relied on (Bitcraze, read at crazyflie-lib-python 0417fba):
//  - cflib/drivers/crazyradio.py: USB 1915:7777; vendor OUT requests (bmRequestType 0x40, wIndex 0, timeout
//    1000 ms) SET_RADIO_CHANNEL 0x01, SET_RADIO_ADDRESS 0x02 (the 5 address bytes as data), SET_DATA_RATE 0x03
//    (0 250K, 1 1M, 2 2M), SET_RADIO_POWER 0x04 (3 = 0 dBm), SET_RADIO_ARD 0x05 (0x80 | bytes, cflib sets 32),
//    SET_RADIO_ARC 0x06, ACK_ENABLE 0x10, SET_CONT_CARRIER 0x20, SCANN_CHANNELS 0x21 (cflib never uses the
//    firmware scan: "Mitigation for Crazyradio firmware bug #9"); at open: set_configuration(1), data rate 2M,
//    channel 2, then (firmware >= 0.4) continuous carrier off, address E7E7E7E7E7, power 0 dBm, ARC 3, ARD 32
//    bytes, ack enable; firmware version = float("%x.%x" % (bcdDevice >> 8, bcdDevice & 0xFF)), >= 0.3
//    required, 0.4 advised. send_packet: bulk OUT endpoint 1, bulk IN endpoint 0x81 (64 bytes), 1000 ms each;
//    a status byte of 0 is "no ack" with retry = ARC; otherwise bit 0 ack, bit 1 power detector, bits 4-7
//    retries, then the ack payload (crtp::DecodeRadioReply reads this).
//  - cflib/crtp/radiodriver.py: ARC 3 (_nr_of_arc_retries) after open; the worker loop (_RadioDriverThread.run):
//    the safelink handshake (up to 10 times send FF 05 01, safelink on if the ack payload is FF 05 01, both
//    toggle bits then start at 0), then: send the current packet; not acked -> resend the same packet (after 100
//    consecutive losses cflib reports "Too many packets lost"); acked with payload -> queue it, back-off reset;
//    acked empty -> after more than 10 empty acks in a row wait up to 10 ms for a host packet, else none;
//    next packet: the host's if one is queued, otherwise the null packet 0xFF. _send_packet_safe: header bits
//    2-3 replaced by (up << 3 | down << 2); down toggles when an acked payload carries bit 2 == down << 2, up
//    toggles on every ack. Scan (scan_interface): ARC 1, for 250K, 1M, 2M in that order every channel 0..125,
//    packet FF, an ack means a copter.
//  - cflib/crtp/radio_link_statistics.py computes its link quality from the retry counts
//    (mean of 10 - retries over the last 100 acks, times 10); LinkStatistics::link_quality here is the share of
//    the last 100 transmissions acknowledged at the first attempt, as crtp_link.h defines it.
//
// Safelink's copter side is in the Crazyflie's nRF51 radio firmware (crazyflie2-nrf-firmware), which was not
// read; the STM32 firmware (crazyflie-firmware 2a18fc2, src/hal/src/radiolink.c) does not look at header bits
// 2-3. The link turns safelink on only after the copter echoes FF 05 01, so a copter without it is unaffected.
// Safelink against a real copter is untested.
//
// Not from cflib: a packet is resent at most kMaxAttemptsPerPacket times and then dropped (counted in
// send_failures), so a silent copter does not block the host's queue forever; cflib resends it indefinitely.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "crtp/decode_result.h"
#include "radio/link_uri.h"

namespace skyshield::radio {

inline constexpr uint16_t kCrazyradioVendorId = 0x1915;
inline constexpr uint16_t kCrazyradioProductId = 0x7777;
inline constexpr uint8_t kCrazyradioOutEndpoint = 0x01;
inline constexpr uint8_t kCrazyradioInEndpoint = 0x81;
inline constexpr uint8_t kVendorOutRequestType = 0x40;  // host to device | vendor | device
inline constexpr unsigned kUsbTimeoutMs = 1000;

enum class CrazyradioRequest : uint8_t {
  kSetRadioChannel = 0x01,
  kSetRadioAddress = 0x02,
  kSetDataRate = 0x03,
  kSetRadioPower = 0x04,
  kSetRadioArd = 0x05,
  kSetRadioArc = 0x06,
  kAckEnable = 0x10,
  kSetContCarrier = 0x20,
};

/// Radio power (SET_RADIO_POWER values, cflib Crazyradio.P_*).
enum class RadioPower : uint8_t { kMinus18dBm = 0, kMinus12dBm = 1, kMinus6dBm = 2, k0dBm = 3 };

/// Everything the dongle is configured with for one link.
struct CrazyradioSettings {
  int channel = 2;                   ///< 0..125
  DataRate rate = DataRate::k2M;
  RadioAddress address = kDefaultRadioAddress;
  RadioPower power = RadioPower::k0dBm;
  uint8_t arc = 3;                   ///< auto retransmit count 0..15 (cflib radiodriver: 3)
  uint8_t ard_ack_bytes = 32;        ///< auto retransmit delay given as ack payload length (cflib: 32 bytes)
  bool ack_enable = true;
  bool try_safelink = true;
};

/// The URI's channel, rate, address and safelink option with cflib's defaults for the rest.
CrazyradioSettings CrazyradioSettingsFor(const RadioUri& uri);

/// One vendor OUT control transfer (bmRequestType 0x40).
struct VendorRequest {
  CrazyradioRequest request;
  uint16_t value = 0;
  uint16_t index = 0;
  std::vector<uint8_t> data;
  bool operator==(const VendorRequest& other) const {
    return request == other.request && value == other.value && index == other.index && data == other.data;
  }
};

/// The requests that configure the dongle, in cflib's order: data rate, channel, continuous carrier off,
/// address, power, ARC, ARD (0x80 | bytes), ack enable.
/// @throws std::invalid_argument if channel is outside 0..125, arc > 15 or ard_ack_bytes > 32.
std::vector<VendorRequest> ConfigurationRequests(const CrazyradioSettings& settings);

/// The firmware version cflib computes from bcdDevice: float("%x.%x" % (major, minor)); 0x0053 is 0.53.
double CrazyradioFirmwareVersion(uint16_t bcd_device);
/// "0.53" (the same digits as text).
std::string FormatCrazyradioFirmwareVersion(uint16_t bcd_device);
/// cflib's minimum for ARC/ARD/ack configuration.
inline constexpr double kMinimumCrazyradioFirmware = 0.4;

/// What one USB reply to a sent packet means for the link.
struct TransmitOutcome {
  enum class Kind {
    kNotAcknowledged,  ///< no ack from the copter (status 0, or ack bit clear)
    kEmptyAck,         ///< acked, no payload
    kNullPacketAck,    ///< acked with a null packet (header & 0xF3 == 0xF3): nothing for the host
    kPacketAck,        ///< acked with a CRTP packet for the host
    kMalformed,        ///< no status byte or an ack payload over 32 bytes / over a CRTP packet's 31 bytes
  };
  Kind kind = Kind::kNotAcknowledged;
  uint8_t retries = 0;  ///< retransmissions used (ARC when the status byte is 0, as in cflib)
  std::vector<uint8_t> packet;  ///< the copter's packet with kPacketAck (and kNullPacketAck)

  bool acknowledged() const { return kind == Kind::kEmptyAck || kind == Kind::kNullPacketAck || kind == Kind::kPacketAck; }
};

/// Reads one USB reply (status byte + ack payload) with crtp::DecodeRadioReply. `arc` is the retry count
/// reported for a status byte of 0. Never throws on bad bytes.
TransmitOutcome ClassifyReply(crtp::ByteSpan usb_reply, uint8_t arc);

/// The share of the last up to 100 transmissions acknowledged at the first attempt (ack with 0 retries).
class LinkQualityWindow {
 public:
  static constexpr size_t kWindow = 100;
  void Record(bool first_attempt_ack);
  /// 1 before any transmission.
  double quality() const;
  size_t size() const { return window_.size(); }

 private:
  std::deque<bool> window_;
  size_t first_attempt_acks_ = 0;
};

/// cflib's wait between polls: 0 after a packet from the copter; after more than 10 empty acks in a row, 10 ms.
class PollBackoff {
 public:
  static constexpr int kEmptyAcksBeforeWaiting = 10;
  static constexpr int kWaitMs = 10;
  /// Updates the count with one acknowledged reply; returns how long to wait for a host packet (ms).
  int OnAck(bool carried_packet);

 private:
  int empty_in_a_row_ = 0;
};

/// Safelink's handshake packet and its expected echo (cflib radiodriver.py).
inline constexpr std::array<uint8_t, 3> kSafelinkHandshake = {0xFF, 0x05, 0x01};
inline constexpr int kSafelinkHandshakeAttempts = 10;

/// Safelink's two toggle bits (cflib _send_packet_safe): bit 3 up, bit 2 down, both 0 after the handshake.
class SafelinkState {
 public:
  /// `header` with bits 2-3 replaced by (up << 3 | down << 2).
  uint8_t Stamp(uint8_t header) const;
  /// After one transfer of a stamped packet: down toggles when an acked payload's bit 2 equals down << 2, up
  /// toggles on every ack. As in cflib, the payload is handed to the host whatever its bit.
  void OnReply(const TransmitOutcome& outcome);
  bool up() const { return up_; }
  bool down() const { return down_; }

 private:
  bool up_ = false;
  bool down_ = false;
};

/// At most this many transmissions of one host packet before it is dropped (see the file comment).
inline constexpr int kMaxAttemptsPerPacket = 100;

// ---- Scan ----

struct FoundCopter {
  int channel = 0;
  DataRate rate = DataRate::k2M;
};

/// One dongle and what answered it.
struct RadioScan {
  int index = 0;
  std::string serial;
  uint16_t bcd_device = 0;
  std::vector<FoundCopter> copters;
  std::string error;  ///< why this dongle could not scan ("busy ..."); empty if it scanned
};

/// The URIs of a scan's copters: radio://<index>/<channel>/<rate>/<address>.
std::vector<std::string> ScanUris(const RadioScan& radio, const RadioAddress& address);

/// Text for a person, one block per dongle:
///   Crazyradio 0 (serial E7E7E7E7E7, firmware 0.53): 2 copter(s) at E7E7E7E7E7
///     radio://0/80/2M/E7E7E7E7E7
/// "no Crazyradio (USB 1915:7777) found" for an empty list.
std::string FormatScanReport(const std::vector<RadioScan>& radios, const RadioAddress& address);

}  // namespace skyshield::radio
