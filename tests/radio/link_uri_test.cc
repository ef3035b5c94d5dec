// Parsing and refusals of radio:// and udp:// URIs; every LinkError text compared byte for byte.

#include "radio/link_uri.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "radio/crtp_link.h"

namespace skyshield::radio {
namespace {

TEST(LinkUri, RadioWithAddress) {
  const RadioUri uri = ParseRadioUri("radio://0/80/2M/E7E7E7E701");
  ASSERT_TRUE(uri.device_index.has_value());
  EXPECT_EQ(*uri.device_index, 0);
  EXPECT_TRUE(uri.device_serial.empty());
  EXPECT_EQ(uri.channel, 80);
  EXPECT_EQ(uri.rate, DataRate::k2M);
  EXPECT_EQ(uri.address, (RadioAddress{0xE7, 0xE7, 0xE7, 0xE7, 0x01}));
  EXPECT_TRUE(uri.safelink);
  EXPECT_EQ(FormatRadioUri(uri), "radio://0/80/2M/E7E7E7E701");
}

TEST(LinkUri, RadioDefaultsAndNormalisation) {
  const RadioUri uri = ParseRadioUri("radio://1/0/250K");
  EXPECT_EQ(*uri.device_index, 1);
  EXPECT_EQ(uri.channel, 0);
  EXPECT_EQ(uri.rate, DataRate::k250K);
  EXPECT_EQ(uri.address, kDefaultRadioAddress);
  EXPECT_EQ(FormatRadioUri(uri), "radio://1/0/250K/E7E7E7E7E7");
  EXPECT_EQ(FormatRadioUri(ParseRadioUri("radio://0/125/1M/0a0b0c0d0e")), "radio://0/125/1M/0A0B0C0D0E");
  EXPECT_EQ(FormatRadioUri(ParseRadioUri("radio://0/080/2M")), "radio://0/80/2M/E7E7E7E7E7");
}

TEST(LinkUri, RadioSerial) {
  // cflib: 10 characters or more, or any non-digit, is a serial (compared upper-case).
  const RadioUri uri = ParseRadioUri("radio://a1b2c3d4e5/10/2M");
  EXPECT_FALSE(uri.device_index.has_value());
  EXPECT_EQ(uri.device_serial, "A1B2C3D4E5");
  EXPECT_EQ(FormatRadioUri(uri), "radio://A1B2C3D4E5/10/2M/E7E7E7E7E7");
  const RadioUri digits = ParseRadioUri("radio://1234567890/10/2M");
  EXPECT_FALSE(digits.device_index.has_value());
  EXPECT_EQ(digits.device_serial, "1234567890");
  EXPECT_EQ(*ParseRadioUri("radio://123456789/10/2M").device_index, 123456789);
}

TEST(LinkUri, RadioQuery) {
  const RadioUri off = ParseRadioUri("radio://0/80/2M/E7E7E7E7E7?safelink=0&ackfilter=0");
  EXPECT_FALSE(off.safelink);
  EXPECT_FALSE(off.ackfilter);
  EXPECT_EQ(FormatRadioUri(off), "radio://0/80/2M/E7E7E7E7E7?safelink=0&ackfilter=0");
  const RadioUri on = ParseRadioUri("radio://0/80/2M?safelink=1&ackfilter=1");
  EXPECT_TRUE(on.safelink);
  EXPECT_TRUE(on.ackfilter);
  EXPECT_EQ(FormatRadioUri(on), "radio://0/80/2M/E7E7E7E7E7");
}

TEST(LinkUri, Udp) {
  const UdpUri uri = ParseUdpUri("udp://127.0.0.1:19850");
  EXPECT_EQ(uri.host, "127.0.0.1");
  EXPECT_EQ(uri.ipv4, "127.0.0.1");
  EXPECT_EQ(uri.port, 19850);
  EXPECT_EQ(FormatUdpUri(uri), "udp://127.0.0.1:19850");
  const UdpUri local = ParseUdpUri("udp://localhost:1");
  EXPECT_EQ(local.ipv4, "127.0.0.1");
  EXPECT_EQ(FormatUdpUri(local), "udp://localhost:1");
  EXPECT_EQ(ParseUdpUri("udp://192.168.1.5:65535").port, 65535);
}

TEST(LinkUri, ParseLinkUriDispatches) {
  EXPECT_TRUE(std::holds_alternative<RadioUri>(ParseLinkUri("radio://0/80/2M")));
  EXPECT_TRUE(std::holds_alternative<UdpUri>(ParseLinkUri("udp://10.0.0.1:2000")));
  EXPECT_EQ(FormatLinkUri(ParseLinkUri("radio://0/80/2M")), "radio://0/80/2M/E7E7E7E7E7");
  EXPECT_EQ(FormatLinkUri(ParseLinkUri("udp://10.0.0.1:2000")), "udp://10.0.0.1:2000");
}

// Every refusal, byte for byte: LinkError's what() is "<uri>: <problem>".
TEST(LinkUri, RefusalsNameTheUriAndThePart) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", ": unknown scheme (expected radio:// or udp://)"},
      {"RADIO://0/80/2M", "RADIO://0/80/2M: unknown scheme (expected radio:// or udp://)"},
      {"usb://0", "usb://0: unknown scheme (expected radio:// or udp://)"},
      {" radio://0/80/2M", " radio://0/80/2M: unknown scheme (expected radio:// or udp://)"},
      {"radio://", "radio://: no Crazyradio index or serial after radio://"},
      {"radio:///80/2M", "radio:///80/2M: no Crazyradio index or serial after radio://"},
      {"radio://0", "radio://0: expected radio://N/CHANNEL/RATE[/ADDRESS]: channel or rate missing"},
      {"radio://0/80", "radio://0/80: expected radio://N/CHANNEL/RATE[/ADDRESS]: channel or rate missing"},
      {"radio://0/80/2M/E7E7E7E7E7/x",
       "radio://0/80/2M/E7E7E7E7E7/x: expected radio://N/CHANNEL/RATE[/ADDRESS]: too many parts after the address"},
      {"radio://0/126/2M", "radio://0/126/2M: channel \"126\" is not in 0..125"},
      {"radio://0/999/2M", "radio://0/999/2M: channel \"999\" is not in 0..125"},
      {"radio://0/1000/2M", "radio://0/1000/2M: channel \"1000\" is not in 0..125"},
      {"radio://0/-1/2M", "radio://0/-1/2M: channel \"-1\" is not a decimal number"},
      {"radio://0/+1/2M", "radio://0/+1/2M: channel \"+1\" is not a decimal number"},
      {"radio://0//2M", "radio://0//2M: channel \"\" is not a decimal number"},
      {"radio://0/8a/2M", "radio://0/8a/2M: channel \"8a\" is not a decimal number"},
      {"radio://0/80/2m", "radio://0/80/2m: data rate \"2m\" is not 250K, 1M or 2M"},
      {"radio://0/80/3M", "radio://0/80/3M: data rate \"3M\" is not 250K, 1M or 2M"},
      {"radio://0/80/", "radio://0/80/: data rate \"\" is not 250K, 1M or 2M"},
      {"radio://0/80/250k", "radio://0/80/250k: data rate \"250k\" is not 250K, 1M or 2M"},
      {"radio://0/80/2M/", "radio://0/80/2M/: address \"\" is not 10 hex digits"},
      {"radio://0/80/2M/E7E7E7E7", "radio://0/80/2M/E7E7E7E7: address \"E7E7E7E7\" is not 10 hex digits"},
      {"radio://0/80/2M/E7E7E7E7E7E7", "radio://0/80/2M/E7E7E7E7E7E7: address \"E7E7E7E7E7E7\" is not 10 hex digits"},
      {"radio://0/80/2M/E7E7E7E7G7", "radio://0/80/2M/E7E7E7E7G7: address \"E7E7E7E7G7\" is not 10 hex digits"},
      {"radio://0/80/2M/0xE7E7E7E7", "radio://0/80/2M/0xE7E7E7E7: address \"0xE7E7E7E7\" is not 10 hex digits"},
      {"radio://-1/80/2M", "radio://-1/80/2M: Crazyradio index or serial \"-1\" has a character other than a letter or digit"},
      {"radio://ab_cd/80/2M",
       "radio://ab_cd/80/2M: Crazyradio index or serial \"ab_cd\" has a character other than a letter or digit"},
      {"radio://" + std::string(33, 'A') + "/80/2M",
       "radio://" + std::string(33, 'A') + "/80/2M: Crazyradio serial \"" + std::string(33, 'A') +
           "\" is longer than 32 characters"},
      {"radio://0/80/2M?", "radio://0/80/2M?: empty query after '?'"},
      {"radio://0/80/2M?safelink", "radio://0/80/2M?safelink: query item \"safelink\" is not KEY=VALUE"},
      {"radio://0/80/2M?safelink=2", "radio://0/80/2M?safelink=2: query value \"2\" of safelink is not 0 or 1"},
      {"radio://0/80/2M?ackfilter=", "radio://0/80/2M?ackfilter=: query value \"\" of ackfilter is not 0 or 1"},
      {"radio://0/80/2M?rate_limit=100",
       "radio://0/80/2M?rate_limit=100: unknown query key \"rate_limit\" (known: safelink, ackfilter)"},
      {"radio://0/80/2M?safelink=1&safelink=0",
       "radio://0/80/2M?safelink=1&safelink=0: query key \"safelink\" given twice"},
      {"radio://0/80/2M?safelink=1&", "radio://0/80/2M?safelink=1&: query item \"\" is not KEY=VALUE"},
      {"udp://", "udp://: expected udp://HOST:PORT: no port"},
      {"udp://127.0.0.1", "udp://127.0.0.1: expected udp://HOST:PORT: no port"},
      {"udp://:19850", "udp://:19850: expected udp://HOST:PORT: no host"},
      {"udp://127.0.0.1:", "udp://127.0.0.1:: port \"\" is not a decimal number"},
      {"udp://127.0.0.1:0", "udp://127.0.0.1:0: port \"0\" is not in 1..65535"},
      {"udp://127.0.0.1:65536", "udp://127.0.0.1:65536: port \"65536\" is not in 1..65535"},
      {"udp://127.0.0.1:123456", "udp://127.0.0.1:123456: port \"123456\" is not in 1..65535"},
      {"udp://127.0.0.1:80a", "udp://127.0.0.1:80a: port \"80a\" is not a decimal number"},
      {"udp://127.0.0.1:19850/", "udp://127.0.0.1:19850/: port \"19850/\" is not a decimal number"},
      {"udp://256.0.0.1:1", "udp://256.0.0.1:1: host \"256.0.0.1\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://1.2.3:1", "udp://1.2.3:1: host \"1.2.3\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://1.2.3.4.5:1", "udp://1.2.3.4.5:1: host \"1.2.3.4.5\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://01.2.3.4:1", "udp://01.2.3.4:1: host \"01.2.3.4\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://1..3.4:1", "udp://1..3.4:1: host \"1..3.4\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://example.com:1", "udp://example.com:1: host \"example.com\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://LOCALHOST:1", "udp://LOCALHOST:1: host \"LOCALHOST\" is not an IPv4 address (a.b.c.d) or localhost"},
      {"udp://[::1]:1", "udp://[::1]:1: host \"[::1]\" is not an IPv4 address (a.b.c.d) or localhost"},
  };
  for (const auto& [uri, message] : cases) {
    try {
      ParseLinkUri(uri);
      ADD_FAILURE() << "accepted: " << uri;
    } catch (const LinkError& error) {
      EXPECT_EQ(std::string(error.what()), message);
      EXPECT_EQ(error.uri(), uri);
    }
  }
}

TEST(LinkUri, SchemeSpecificParsersRefuseTheOtherScheme) {
  EXPECT_THROW(ParseRadioUri("udp://127.0.0.1:1"), LinkError);
  EXPECT_THROW(ParseUdpUri("radio://0/80/2M"), LinkError);
  try {
    ParseUdpUri("radio://0/80/2M");
  } catch (const LinkError& error) {
    EXPECT_EQ(std::string(error.what()), "radio://0/80/2M: not a udp:// URI");
  }
}

TEST(LinkUri, DataRateNames) {
  EXPECT_STREQ(DataRateName(DataRate::k250K), "250K");
  EXPECT_STREQ(DataRateName(DataRate::k1M), "1M");
  EXPECT_STREQ(DataRateName(DataRate::k2M), "2M");
  EXPECT_EQ(FormatRadioAddress({0x00, 0x01, 0xAB, 0xCD, 0xFF}), "0001ABCDFF");
}

}  // namespace
}  // namespace skyshield::radio
