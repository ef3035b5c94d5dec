// The Crazyradio protocol as pure functions: request bytes, reply classification, link quality, back-off,
// safelink bits, firmware version, scan report.

#include "radio/crazyradio_protocol.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "crtp/crtp_packet.h"

namespace skyshield::radio {
namespace {

using Kind = TransmitOutcome::Kind;

TransmitOutcome Classify(const std::vector<uint8_t>& reply, uint8_t arc = 3) {
  return ClassifyReply(crtp::ByteSpan{reply.data(), reply.size()}, arc);
}

TEST(CrazyradioSettings, FromTheUri) {
  const CrazyradioSettings settings = CrazyradioSettingsFor(ParseRadioUri("radio://0/80/250K/E7E7E7E701?safelink=0"));
  EXPECT_EQ(settings.channel, 80);
  EXPECT_EQ(settings.rate, DataRate::k250K);
  EXPECT_EQ(settings.address, (RadioAddress{0xE7, 0xE7, 0xE7, 0xE7, 0x01}));
  EXPECT_FALSE(settings.try_safelink);
  // cflib defaults for the rest.
  EXPECT_EQ(settings.power, RadioPower::k0dBm);
  EXPECT_EQ(settings.arc, 3);
  EXPECT_EQ(settings.ard_ack_bytes, 32);
  EXPECT_TRUE(settings.ack_enable);
}

TEST(CrazyradioSettings, ConfigurationRequestsByteExact) {
  const std::vector<VendorRequest> requests =
      ConfigurationRequests(CrazyradioSettingsFor(ParseRadioUri("radio://0/80/1M/0102030405")));
  const std::vector<VendorRequest> expected = {
      {CrazyradioRequest::kSetDataRate, 1, 0, {}},
      {CrazyradioRequest::kSetRadioChannel, 80, 0, {}},
      {CrazyradioRequest::kSetContCarrier, 0, 0, {}},
      {CrazyradioRequest::kSetRadioAddress, 0, 0, {0x01, 0x02, 0x03, 0x04, 0x05}},
      {CrazyradioRequest::kSetRadioPower, 3, 0, {}},
      {CrazyradioRequest::kSetRadioArc, 3, 0, {}},
      {CrazyradioRequest::kSetRadioArd, 0xA0, 0, {}},  // 0x80 | 32 bytes
      {CrazyradioRequest::kAckEnable, 1, 0, {}},
  };
  EXPECT_EQ(requests, expected);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetRadioChannel), 0x01);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetRadioAddress), 0x02);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetDataRate), 0x03);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetRadioPower), 0x04);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetRadioArd), 0x05);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetRadioArc), 0x06);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kAckEnable), 0x10);
  EXPECT_EQ(static_cast<uint8_t>(CrazyradioRequest::kSetContCarrier), 0x20);
  EXPECT_EQ(kVendorOutRequestType, 0x40);
}

TEST(CrazyradioSettings, Preconditions) {
  CrazyradioSettings settings;
  settings.channel = 126;
  EXPECT_THROW(ConfigurationRequests(settings), std::invalid_argument);
  settings.channel = -1;
  EXPECT_THROW(ConfigurationRequests(settings), std::invalid_argument);
  settings = CrazyradioSettings{};
  settings.arc = 16;
  EXPECT_THROW(ConfigurationRequests(settings), std::invalid_argument);
  settings = CrazyradioSettings{};
  settings.ard_ack_bytes = 33;
  EXPECT_THROW(ConfigurationRequests(settings), std::invalid_argument);
}

TEST(CrazyradioFirmware, VersionAsCflibReadsIt) {
  EXPECT_EQ(FormatCrazyradioFirmwareVersion(0x0053), "0.53");
  EXPECT_DOUBLE_EQ(CrazyradioFirmwareVersion(0x0053), 0.53);
  EXPECT_EQ(FormatCrazyradioFirmwareVersion(0x0004), "0.4");
  EXPECT_DOUBLE_EQ(CrazyradioFirmwareVersion(0x0004), 0.4);
  EXPECT_EQ(FormatCrazyradioFirmwareVersion(0x0103), "1.3");
  EXPECT_DOUBLE_EQ(CrazyradioFirmwareVersion(0x0103), 1.3);
  // "%x" reads 0x10 as "10": 0.10 < 0.4, as in cflib.
  EXPECT_LT(CrazyradioFirmwareVersion(0x0010), kMinimumCrazyradioFirmware);
  EXPECT_LT(CrazyradioFirmwareVersion(0x0003), kMinimumCrazyradioFirmware);
}

TEST(ClassifyReply, StatusZeroIsNoAckWithArcRetries) {
  const TransmitOutcome outcome = Classify({0x00}, 3);
  EXPECT_EQ(outcome.kind, Kind::kNotAcknowledged);
  EXPECT_EQ(outcome.retries, 3);
  EXPECT_FALSE(outcome.acknowledged());
  // Payload bytes after a zero status mean nothing (cflib ignores them).
  EXPECT_EQ(Classify({0x00, 0x52, 0x01}, 1).kind, Kind::kNotAcknowledged);
}

TEST(ClassifyReply, AckBitRetriesAndPayload) {
  const TransmitOutcome empty = Classify({0x01});
  EXPECT_EQ(empty.kind, Kind::kEmptyAck);
  EXPECT_EQ(empty.retries, 0);
  EXPECT_TRUE(empty.acknowledged());

  const TransmitOutcome packet = Classify({0x21, 0x52, 0x01, 0x02});  // ack, 2 retries
  EXPECT_EQ(packet.kind, Kind::kPacketAck);
  EXPECT_EQ(packet.retries, 2);
  EXPECT_EQ(packet.packet, (std::vector<uint8_t>{0x52, 0x01, 0x02}));

  const TransmitOutcome lost = Classify({0xF2});  // power detector, 15 retries, no ack bit
  EXPECT_EQ(lost.kind, Kind::kNotAcknowledged);
  EXPECT_EQ(lost.retries, 15);

  // A null packet with any link bits (0xF3 after masking) is nothing for the host.
  EXPECT_EQ(Classify({0x01, 0xFF}).kind, Kind::kNullPacketAck);
  EXPECT_EQ(Classify({0x01, 0xF3, 0x01, 0x40}).kind, Kind::kNullPacketAck);
  EXPECT_EQ(Classify({0x01, 0xF7}).kind, Kind::kNullPacketAck);
}

TEST(ClassifyReply, MalformedRepliesAreNotThrown) {
  EXPECT_EQ(Classify({}).kind, Kind::kMalformed);
  std::vector<uint8_t> too_long(1 + 33, 0x11);
  too_long[0] = 0x01;
  EXPECT_EQ(Classify(too_long).kind, Kind::kMalformed);  // over the nRF24's 32 bytes
  std::vector<uint8_t> over_crtp(1 + 32, 0x11);
  over_crtp[0] = 0x01;
  EXPECT_EQ(Classify(over_crtp).kind, Kind::kMalformed);  // 32 bytes fit the radio but not a CRTP packet
  std::vector<uint8_t> largest(1 + 31, 0x11);
  largest[0] = 0x01;
  EXPECT_EQ(Classify(largest).kind, Kind::kPacketAck);
  EXPECT_EQ(ClassifyReply(crtp::ByteSpan{nullptr, 0}, 3).kind, Kind::kMalformed);
}

TEST(LinkQualityWindow, ShareOfFirstAttemptAcksOverTheLast100) {
  LinkQualityWindow window;
  EXPECT_DOUBLE_EQ(window.quality(), 1.0);
  for (int i = 0; i < 50; ++i) window.Record(true);
  for (int i = 0; i < 50; ++i) window.Record(false);
  EXPECT_DOUBLE_EQ(window.quality(), 0.5);
  EXPECT_EQ(window.size(), 100u);
  for (int i = 0; i < 25; ++i) window.Record(false);  // pushes 25 of the first 50 successes out
  EXPECT_DOUBLE_EQ(window.quality(), 0.25);
  EXPECT_EQ(window.size(), 100u);
  for (int i = 0; i < 100; ++i) window.Record(true);
  EXPECT_DOUBLE_EQ(window.quality(), 1.0);
  LinkQualityWindow short_window;
  short_window.Record(true);
  short_window.Record(false);
  short_window.Record(false);
  short_window.Record(true);
  EXPECT_DOUBLE_EQ(short_window.quality(), 0.5);
}

TEST(PollBackoff, WaitsAfterMoreThanTenEmptyAcks) {
  PollBackoff backoff;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(backoff.OnAck(false), 0) << i;
  EXPECT_EQ(backoff.OnAck(false), 10);
  EXPECT_EQ(backoff.OnAck(false), 10);
  EXPECT_EQ(backoff.OnAck(true), 0);  // a packet from the copter resets it
  EXPECT_EQ(backoff.OnAck(false), 0);
}

TEST(Safelink, StampsAndToggles) {
  SafelinkState safelink;
  EXPECT_EQ(safelink.Stamp(0x3C), 0x30);  // both bits 0 after the handshake
  EXPECT_EQ(safelink.Stamp(0xFF), 0xF3);

  // Ack without payload: up toggles.
  safelink.OnReply(Classify({0x01}));
  EXPECT_TRUE(safelink.up());
  EXPECT_FALSE(safelink.down());
  EXPECT_EQ(safelink.Stamp(0x3C), 0x38);

  // Ack with a payload whose bit 2 equals down << 2 (0): down toggles too.
  safelink.OnReply(Classify({0x01, 0x52, 0x01}));
  EXPECT_FALSE(safelink.up());
  EXPECT_TRUE(safelink.down());
  EXPECT_EQ(safelink.Stamp(0x3C), 0x34);

  // A payload with the old bit (bit 2 clear while down is 1): down stays.
  safelink.OnReply(Classify({0x01, 0x52, 0x02}));
  EXPECT_TRUE(safelink.up());
  EXPECT_TRUE(safelink.down());
  EXPECT_EQ(safelink.Stamp(0x3C), 0x3C);

  // No ack: nothing changes.
  safelink.OnReply(Classify({0x00}));
  EXPECT_TRUE(safelink.up());
  EXPECT_TRUE(safelink.down());
  EXPECT_EQ(kSafelinkHandshake, (std::array<uint8_t, 3>{0xFF, 0x05, 0x01}));
}

TEST(ScanReport, Formatting) {
  EXPECT_EQ(FormatScanReport({}, kDefaultRadioAddress), "no Crazyradio (USB 1915:7777) found\n");
  RadioScan first;
  first.index = 0;
  first.serial = "E7E7E7E7E7";
  first.bcd_device = 0x0053;
  first.copters = {{80, DataRate::k2M}, {10, DataRate::k250K}};
  RadioScan busy;
  busy.index = 1;
  busy.bcd_device = 0x0103;
  busy.error = "Crazyradio is busy";
  EXPECT_EQ(ScanUris(first, kDefaultRadioAddress),
            (std::vector<std::string>{"radio://0/80/2M/E7E7E7E7E7", "radio://0/10/250K/E7E7E7E7E7"}));
  EXPECT_EQ(FormatScanReport({first, busy}, {0xE7, 0xE7, 0xE7, 0xE7, 0x01}),
            "Crazyradio 0 (serial E7E7E7E7E7, firmware 0.53): 2 copter(s) at E7E7E7E701\n"
            "  radio://0/80/2M/E7E7E7E701\n"
            "  radio://0/10/250K/E7E7E7E701\n"
            "Crazyradio 1 (serial ?, firmware 1.3): Crazyradio is busy\n");
}

}  // namespace
}  // namespace skyshield::radio
