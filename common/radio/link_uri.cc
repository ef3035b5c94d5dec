// link_uri.h documents the contract and the sources relied on.

#include "radio/link_uri.h"

#include <cctype>
#include <string_view>
#include <vector>

#include "radio/crtp_link.h"

namespace skyshield::radio {
namespace {

constexpr std::string_view kRadioScheme = "radio://";
constexpr std::string_view kUdpScheme = "udp://";

bool AllDigits(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

std::string Quoted(std::string_view text) { return "\"" + std::string(text) + "\""; }

/// Decimal digits (1..max_digits of them) to a value; nullopt if not that.
std::optional<long> ParseDecimal(std::string_view text, size_t max_digits) {
  if (!AllDigits(text) || text.size() > max_digits) return std::nullopt;
  long value = 0;
  for (const char c : text) value = value * 10 + (c - '0');
  return value;
}

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    if (end == std::string_view::npos) {
      parts.push_back(text.substr(start));
      return parts;
    }
    parts.push_back(text.substr(start, end - start));
    start = end + 1;
  }
}

int HexDigitValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void ParseDevice(const std::string& uri, std::string_view device, RadioUri* result) {
  if (device.empty()) throw LinkError(uri, "no Crazyradio index or serial after radio://");
  // cflib radiodriver.py: fewer than 10 characters, all digits, is an index.
  if (AllDigits(device) && device.size() < 10) {
    result->device_index = static_cast<int>(*ParseDecimal(device, 9));
    return;
  }
  if (device.size() > 32) throw LinkError(uri, "Crazyradio serial " + Quoted(device) + " is longer than 32 characters");
  for (const char c : device) {
    if (!std::isalnum(static_cast<unsigned char>(c))) {
      throw LinkError(uri, "Crazyradio index or serial " + Quoted(device) + " has a character other than a letter or digit");
    }
  }
  for (const char c : device) result->device_serial.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
}

void ParseQuery(const std::string& uri, std::string_view query, RadioUri* result) {
  bool seen_safelink = false;
  bool seen_ackfilter = false;
  for (const std::string_view item : Split(query, '&')) {
    const size_t equals = item.find('=');
    if (equals == std::string_view::npos) throw LinkError(uri, "query item " + Quoted(item) + " is not KEY=VALUE");
    const std::string_view key = item.substr(0, equals);
    const std::string_view value = item.substr(equals + 1);
    bool* target = nullptr;
    bool* seen = nullptr;
    if (key == "safelink") {
      target = &result->safelink;
      seen = &seen_safelink;
    } else if (key == "ackfilter") {
      target = &result->ackfilter;
      seen = &seen_ackfilter;
    } else {
      throw LinkError(uri, "unknown query key " + Quoted(key) + " (known: safelink, ackfilter)");
    }
    if (*seen) throw LinkError(uri, "query key " + Quoted(key) + " given twice");
    *seen = true;
    if (value == "1") {
      *target = true;
    } else if (value == "0") {
      *target = false;
    } else {
      throw LinkError(uri, "query value " + Quoted(value) + " of " + std::string(key) + " is not 0 or 1");
    }
  }
}

RadioUri ParseRadio(const std::string& uri) {
  std::string_view rest = std::string_view(uri).substr(kRadioScheme.size());
  RadioUri result;
  const size_t question = rest.find('?');
  if (question != std::string_view::npos) {
    const std::string_view query = rest.substr(question + 1);
    if (query.empty()) throw LinkError(uri, "empty query after '?'");
    ParseQuery(uri, query, &result);
    rest = rest.substr(0, question);
  }
  const std::vector<std::string_view> parts = Split(rest, '/');
  ParseDevice(uri, parts[0], &result);
  if (parts.size() < 3) throw LinkError(uri, "expected radio://N/CHANNEL/RATE[/ADDRESS]: channel or rate missing");
  if (parts.size() > 4) throw LinkError(uri, "expected radio://N/CHANNEL/RATE[/ADDRESS]: too many parts after the address");

  if (!AllDigits(parts[1])) throw LinkError(uri, "channel " + Quoted(parts[1]) + " is not a decimal number");
  const std::optional<long> channel = ParseDecimal(parts[1], 3);
  if (!channel || *channel > kMaxRadioChannel) throw LinkError(uri, "channel " + Quoted(parts[1]) + " is not in 0..125");
  result.channel = static_cast<int>(*channel);

  if (parts[2] == "250K") {
    result.rate = DataRate::k250K;
  } else if (parts[2] == "1M") {
    result.rate = DataRate::k1M;
  } else if (parts[2] == "2M") {
    result.rate = DataRate::k2M;
  } else {
    throw LinkError(uri, "data rate " + Quoted(parts[2]) + " is not 250K, 1M or 2M");
  }

  if (parts.size() == 4) {
    const std::string_view address = parts[3];
    if (address.size() != 10) throw LinkError(uri, "address " + Quoted(address) + " is not 10 hex digits");
    for (size_t i = 0; i < 5; ++i) {
      const int high = HexDigitValue(address[2 * i]);
      const int low = HexDigitValue(address[2 * i + 1]);
      if (high < 0 || low < 0) throw LinkError(uri, "address " + Quoted(address) + " is not 10 hex digits");
      result.address[i] = static_cast<uint8_t>(high << 4 | low);
    }
  }
  return result;
}

/// An IPv4 literal: four decimal parts 0..255 without leading zeros.
bool IsIpv4Literal(std::string_view host) {
  const std::vector<std::string_view> parts = Split(host, '.');
  if (parts.size() != 4) return false;
  for (const std::string_view part : parts) {
    const std::optional<long> value = ParseDecimal(part, 3);
    if (!value || *value > 255 || (part.size() > 1 && part[0] == '0')) return false;
  }
  return true;
}

UdpUri ParseUdp(const std::string& uri) {
  const std::string_view rest = std::string_view(uri).substr(kUdpScheme.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos) throw LinkError(uri, "expected udp://HOST:PORT: no port");
  const std::string_view host = rest.substr(0, colon);
  const std::string_view port = rest.substr(colon + 1);
  UdpUri result;
  if (host.empty()) throw LinkError(uri, "expected udp://HOST:PORT: no host");
  if (host == "localhost") {
    result.ipv4 = "127.0.0.1";
  } else if (IsIpv4Literal(host)) {
    result.ipv4 = std::string(host);
  } else {
    throw LinkError(uri, "host " + Quoted(host) + " is not an IPv4 address (a.b.c.d) or localhost");
  }
  result.host = std::string(host);
  if (!AllDigits(port)) throw LinkError(uri, "port " + Quoted(port) + " is not a decimal number");
  const std::optional<long> value = ParseDecimal(port, 5);
  if (!value || *value < 1 || *value > 65535) throw LinkError(uri, "port " + Quoted(port) + " is not in 1..65535");
  result.port = static_cast<uint16_t>(*value);
  return result;
}

bool StartsWith(const std::string& text, std::string_view prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

const char* DataRateName(DataRate rate) {
  switch (rate) {
    case DataRate::k250K:
      return "250K";
    case DataRate::k1M:
      return "1M";
    case DataRate::k2M:
      return "2M";
  }
  return "?";
}

LinkUri ParseLinkUri(const std::string& uri) {
  if (StartsWith(uri, kRadioScheme)) return ParseRadio(uri);
  if (StartsWith(uri, kUdpScheme)) return ParseUdp(uri);
  throw LinkError(uri, "unknown scheme (expected radio:// or udp://)");
}

RadioUri ParseRadioUri(const std::string& uri) {
  if (!StartsWith(uri, kRadioScheme)) throw LinkError(uri, "not a radio:// URI");
  return ParseRadio(uri);
}

UdpUri ParseUdpUri(const std::string& uri) {
  if (!StartsWith(uri, kUdpScheme)) throw LinkError(uri, "not a udp:// URI");
  return ParseUdp(uri);
}

std::string FormatRadioAddress(const RadioAddress& address) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string text;
  for (const uint8_t byte : address) {
    text.push_back(kDigits[byte >> 4]);
    text.push_back(kDigits[byte & 0x0F]);
  }
  return text;
}

std::string FormatRadioUri(const RadioUri& uri) {
  std::string text = std::string(kRadioScheme);
  text += uri.device_index ? std::to_string(*uri.device_index) : uri.device_serial;
  text += "/" + std::to_string(uri.channel) + "/" + DataRateName(uri.rate) + "/" + FormatRadioAddress(uri.address);
  std::string query;
  if (!uri.safelink) query += "safelink=0";
  if (!uri.ackfilter) query += std::string(query.empty() ? "" : "&") + "ackfilter=0";
  if (!query.empty()) text += "?" + query;
  return text;
}

std::string FormatUdpUri(const UdpUri& uri) {
  return std::string(kUdpScheme) + uri.host + ":" + std::to_string(uri.port);
}

std::string FormatLinkUri(const LinkUri& uri) {
  if (const auto* radio = std::get_if<RadioUri>(&uri)) return FormatRadioUri(*radio);
  return FormatUdpUri(std::get<UdpUri>(uri));
}

}  // namespace skyshield::radio
