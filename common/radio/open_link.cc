// OpenLink (crtp_link.h): parses the URI (link_uri.h) and opens the link its scheme names.

#include <memory>
#include <string>
#include <variant>

#include "radio/crazyradio_link.h"
#include "radio/crtp_link.h"
#include "radio/link_uri.h"
#include "radio/udp_link.h"

namespace skyshield::radio {

std::unique_ptr<CrtpLink> OpenLink(const std::string& uri) {
  const LinkUri parsed = ParseLinkUri(uri);
  if (const auto* radio = std::get_if<RadioUri>(&parsed)) return std::make_unique<CrazyradioLink>(*radio);
  return std::make_unique<UdpLink>(std::get<UdpUri>(parsed));
}

}  // namespace skyshield::radio
