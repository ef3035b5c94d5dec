#pragma once

// Link URIs, parsed and validated into typed values: `radio://N/CH/RATE[/ADDRESS][?QUERY]` for a Crazyradio and
// `udp://HOST:PORT` for one CRTP packet per UDP datagram.
//
// Sources relied on (Bitcraze, read at crazyflie-lib-python 0417fba): cflib/crtp/radiodriver.py
// `RadioDriver.parse_uri` (a device part of fewer than 10 characters, all digits, is an index, anything else a
// serial compared upper-case with the dongles' iSerialNumber; rates 250K / 1M / 2M; the address is hex, its
// first digit pair the first byte given to SET_RADIO_ADDRESS; default address E7E7E7E7E7) and
// cflib/crtp/udpdriver.py (`udp://<host>:<port>`).
//
// Grammar accepted here (stricter than cflib, which silently falls back to channel 2 or 2M on a bad part):
//   radio://DEVICE/CHANNEL/RATE[/ADDRESS][?KEY=VALUE[&KEY=VALUE]]
//     DEVICE   decimal index (1..9 digits) or serial (1..32 letters and digits, kept upper-case)
//     CHANNEL  decimal 0..125 (1..3 digits)
//     RATE     exactly `250K`, `1M` or `2M`
//     ADDRESS  exactly 10 hex digits (either case), default E7E7E7E7E7
//     KEY      `safelink` or `ackfilter`, VALUE `0` or `1`, each key at most once. Two of the four options of
//              Bitcraze's crazyflie-link-cpp URIs (src/Connection.cpp at 6250dbb: safelink, autoping, ackfilter,
//              broadcast, each `=0|1`, all but broadcast default 1); autoping and broadcast are refused here.
//              cflib's radiodriver.py (0417fba) knows no such option (its query has only rate_limit, refused
//              here). safelink=1 (default) means: use safelink if the copter answers the handshake (as cflib
//              does always); safelink=0 never tries it. ackfilter is accepted for compatibility and has no
//              effect: empty acks and null packets are never handed to the host.
//   udp://HOST:PORT
//     HOST     an IPv4 literal (four decimal parts 0..255, no leading zeros) or `localhost` (127.0.0.1)
//     PORT     decimal 1..65535
// Anything else (spaces, upper-case scheme, missing or extra parts) is refused.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

namespace skyshield::radio {

/// nRF24 data rates, numbered as the Crazyradio's SET_DATA_RATE value (cflib crazyradio.py DR_*).
enum class DataRate : uint8_t { k250K = 0, k1M = 1, k2M = 2 };

/// "250K", "1M" or "2M".
const char* DataRateName(DataRate rate);

inline constexpr int kMaxRadioChannel = 125;
/// The 5-byte radio address, first byte first as written in the URI (E7E7E7E701 is {E7, E7, E7, E7, 01}).
using RadioAddress = std::array<uint8_t, 5>;
inline constexpr RadioAddress kDefaultRadioAddress = {0xE7, 0xE7, 0xE7, 0xE7, 0xE7};

/// `radio://DEVICE/CHANNEL/RATE/ADDRESS`.
struct RadioUri {
  std::optional<int> device_index;  ///< set when DEVICE is an index
  std::string device_serial;        ///< set (upper-case) when DEVICE is a serial; empty with an index
  int channel = 0;                  ///< 0..125
  DataRate rate = DataRate::k2M;
  RadioAddress address = kDefaultRadioAddress;
  bool safelink = true;   ///< try the safelink handshake
  bool ackfilter = true;  ///< accepted, no effect (see the file comment)
};

/// `udp://HOST:PORT`.
struct UdpUri {
  std::string host;       ///< as written: an IPv4 literal or "localhost"
  std::string ipv4;       ///< the dotted address to use ("127.0.0.1" for localhost)
  uint16_t port = 0;      ///< 1..65535
};

using LinkUri = std::variant<RadioUri, UdpUri>;

/// Parses `uri` (either scheme).
/// @throws LinkError naming `uri` and the part that is wrong ("radio://0/126/2M: channel \"126\" is not in 0..125").
LinkUri ParseLinkUri(const std::string& uri);
/// @throws LinkError as ParseLinkUri, also for a udp:// URI.
RadioUri ParseRadioUri(const std::string& uri);
/// @throws LinkError as ParseLinkUri, also for a radio:// URI.
UdpUri ParseUdpUri(const std::string& uri);

/// The normalised form: `radio://0/80/2M/E7E7E7E7E7` (address always written, upper-case; the query only for
/// non-default options, `?safelink=0`), `udp://127.0.0.1:19850`.
std::string FormatRadioUri(const RadioUri& uri);
std::string FormatUdpUri(const UdpUri& uri);
std::string FormatLinkUri(const LinkUri& uri);

/// "E7E7E7E7E7".
std::string FormatRadioAddress(const RadioAddress& address);

}  // namespace skyshield::radio
