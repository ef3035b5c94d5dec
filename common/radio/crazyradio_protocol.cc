// crazyradio_protocol.h documents the contract and the sources relied on.

#include "radio/crazyradio_protocol.h"

#include <cstdio>
#include <stdexcept>

#include "crtp/crazyradio_reply.h"
#include "crtp/crtp_packet.h"

namespace skyshield::radio {

CrazyradioSettings CrazyradioSettingsFor(const RadioUri& uri) {
  CrazyradioSettings settings;
  settings.channel = uri.channel;
  settings.rate = uri.rate;
  settings.address = uri.address;
  settings.try_safelink = uri.safelink;
  return settings;
}

std::vector<VendorRequest> ConfigurationRequests(const CrazyradioSettings& settings) {
  if (settings.channel < 0 || settings.channel > kMaxRadioChannel) {
    throw std::invalid_argument("CrazyradioSettings: channel must be in 0..125, got " + std::to_string(settings.channel));
  }
  if (settings.arc > 15) {
    throw std::invalid_argument("CrazyradioSettings: arc must be in 0..15, got " + std::to_string(settings.arc));
  }
  if (settings.ard_ack_bytes > 32) {
    throw std::invalid_argument("CrazyradioSettings: ard_ack_bytes must be in 0..32, got " +
                                std::to_string(settings.ard_ack_bytes));
  }
  std::vector<VendorRequest> requests;
  requests.push_back({CrazyradioRequest::kSetDataRate, static_cast<uint16_t>(settings.rate), 0, {}});
  requests.push_back({CrazyradioRequest::kSetRadioChannel, static_cast<uint16_t>(settings.channel), 0, {}});
  requests.push_back({CrazyradioRequest::kSetContCarrier, 0, 0, {}});
  requests.push_back({CrazyradioRequest::kSetRadioAddress, 0, 0,
                      std::vector<uint8_t>(settings.address.begin(), settings.address.end())});
  requests.push_back({CrazyradioRequest::kSetRadioPower, static_cast<uint16_t>(settings.power), 0, {}});
  requests.push_back({CrazyradioRequest::kSetRadioArc, settings.arc, 0, {}});
  requests.push_back({CrazyradioRequest::kSetRadioArd, static_cast<uint16_t>(0x80 | settings.ard_ack_bytes), 0, {}});
  requests.push_back({CrazyradioRequest::kAckEnable, static_cast<uint16_t>(settings.ack_enable ? 1 : 0), 0, {}});
  return requests;
}

std::string FormatCrazyradioFirmwareVersion(uint16_t bcd_device) {
  // cflib: '{0:x}.{1:x}'.format(bcdDevice >> 8, bcdDevice & 0x0FF)
  char text[16];
  std::snprintf(text, sizeof(text), "%x.%x", static_cast<unsigned>(bcd_device >> 8), static_cast<unsigned>(bcd_device & 0xFF));
  return text;
}

double CrazyradioFirmwareVersion(uint16_t bcd_device) {
  // The hex digits read as a decimal number, as cflib's float() of the text does.
  const std::string text = FormatCrazyradioFirmwareVersion(bcd_device);
  double value = 0.0;
  double scale = 0.1;
  bool fraction = false;
  for (const char c : text) {
    if (c == '.') {
      fraction = true;
      continue;
    }
    // %x only writes 0-9 and a-f; a letter makes cflib's float() fail, here it counts as 0.
    const int digit = (c >= '0' && c <= '9') ? c - '0' : 0;
    if (fraction) {
      value += digit * scale;
      scale /= 10.0;
    } else {
      value = value * 10.0 + digit;
    }
  }
  return value;
}

TransmitOutcome ClassifyReply(crtp::ByteSpan usb_reply, uint8_t arc) {
  TransmitOutcome outcome;
  const crtp::DecodeResult<crtp::RadioReply> reply = crtp::DecodeRadioReply(usb_reply);
  if (!reply.ok()) {
    outcome.kind = TransmitOutcome::Kind::kMalformed;
    return outcome;
  }
  // cflib crazyradio.py send_packet: a status byte of 0 is no ack with retry = ARC.
  if (usb_reply.data[0] == 0) {
    outcome.kind = TransmitOutcome::Kind::kNotAcknowledged;
    outcome.retries = arc;
    return outcome;
  }
  outcome.retries = reply.value().retry_count;
  if (!reply.value().ack) {
    outcome.kind = TransmitOutcome::Kind::kNotAcknowledged;
    return outcome;
  }
  const std::vector<uint8_t>& payload = reply.value().payload;
  if (payload.empty()) {
    outcome.kind = TransmitOutcome::Kind::kEmptyAck;
    return outcome;
  }
  if (payload.size() > 1 + crtp::kMaxPayloadSize) {
    outcome.kind = TransmitOutcome::Kind::kMalformed;
    return outcome;
  }
  outcome.kind = crtp::IsNullPacket(crtp::AsSpan(payload)) ? TransmitOutcome::Kind::kNullPacketAck
                                                            : TransmitOutcome::Kind::kPacketAck;
  outcome.packet = payload;
  return outcome;
}

void LinkQualityWindow::Record(bool first_attempt_ack) {
  window_.push_back(first_attempt_ack);
  if (first_attempt_ack) ++first_attempt_acks_;
  if (window_.size() > kWindow) {
    if (window_.front()) --first_attempt_acks_;
    window_.pop_front();
  }
}

double LinkQualityWindow::quality() const {
  if (window_.empty()) return 1.0;
  return static_cast<double>(first_attempt_acks_) / static_cast<double>(window_.size());
}

int PollBackoff::OnAck(bool carried_packet) {
  if (carried_packet) {
    empty_in_a_row_ = 0;
    return 0;
  }
  ++empty_in_a_row_;
  if (empty_in_a_row_ > kEmptyAcksBeforeWaiting) {
    empty_in_a_row_ = kEmptyAcksBeforeWaiting;
    return kWaitMs;
  }
  return 0;
}

uint8_t SafelinkState::Stamp(uint8_t header) const {
  return static_cast<uint8_t>((header & 0xF3) | (up_ ? 0x08 : 0x00) | (down_ ? 0x04 : 0x00));
}

void SafelinkState::OnReply(const TransmitOutcome& outcome) {
  if (!outcome.acknowledged()) return;
  if (!outcome.packet.empty() && (outcome.packet[0] & 0x04) == (down_ ? 0x04 : 0x00)) down_ = !down_;
  up_ = !up_;
}

std::vector<std::string> ScanUris(const RadioScan& radio, const RadioAddress& address) {
  std::vector<std::string> uris;
  for (const FoundCopter& copter : radio.copters) {
    RadioUri uri;
    uri.device_index = radio.index;
    uri.channel = copter.channel;
    uri.rate = copter.rate;
    uri.address = address;
    uris.push_back(FormatRadioUri(uri));
  }
  return uris;
}

std::string FormatScanReport(const std::vector<RadioScan>& radios, const RadioAddress& address) {
  if (radios.empty()) return "no Crazyradio (USB 1915:7777) found\n";
  std::string text;
  for (const RadioScan& radio : radios) {
    text += "Crazyradio " + std::to_string(radio.index) + " (serial " + (radio.serial.empty() ? "?" : radio.serial) +
            ", firmware " + FormatCrazyradioFirmwareVersion(radio.bcd_device) + "): ";
    if (!radio.error.empty()) {
      text += radio.error + "\n";
      continue;
    }
    text += std::to_string(radio.copters.size()) + " copter(s) at " + FormatRadioAddress(address) + "\n";
    for (const std::string& uri : ScanUris(radio, address)) text += "  " + uri + "\n";
  }
  return text;
}

}  // namespace skyshield::radio
