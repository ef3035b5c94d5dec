#include "security/governance_document.h"

#include <sstream>
#include <stdexcept>

#include "security/access_table.h"

namespace skyshield::security {

const char* ProtectionKindName(ProtectionKind kind) {
  switch (kind) {
    case ProtectionKind::kNone: return "NONE";
    case ProtectionKind::kSign: return "SIGN";
    case ProtectionKind::kEncrypt: return "ENCRYPT";
  }
  return "NONE";
}

void RequirePlainXmlText(const std::string& text, const std::string& what) {
  if (text.empty()) throw std::invalid_argument(what + " is empty");
  for (const char c : text) {
    if (c == '<' || c == '>' || c == '&' || c == '"' || c == '\'' || static_cast<unsigned char>(c) < 0x20) {
      throw std::invalid_argument(what + " '" + text + "' holds a character not allowed in plain XML text");
    }
  }
}

std::string DomainsXml(DomainSelection domain, int indent) {
  const std::string pad(static_cast<size_t>(indent), ' ');
  if (domain && (*domain < 0 || *domain > 232)) {
    throw std::invalid_argument("DDS domain id must be in [0, 232], got " + std::to_string(*domain));
  }
  std::ostringstream out;
  out << pad << "<domains>\n";
  if (domain) {
    out << pad << "  <id>" << *domain << "</id>\n";
  } else {
    out << pad << "  <id_range><min>0</min><max>232</max></id_range>\n";
  }
  out << pad << "</domains>\n";
  return out.str();
}

GovernanceRules SkyshieldGovernance(DomainSelection domain) {
  GovernanceRules rules;
  rules.domain = domain;
  for (const std::string& topic : AllTopics()) {
    TopicRule rule;
    rule.topic_expression = topic;
    // health: submessages signed, payload encrypted. A SIGN payload never decoded at the readers in Fast DDS
    // 2.9.1 ("Error decoding encoded payload" for every sample: measured), so readiness never came.
    if (topic == "health") rule.metadata_protection = ProtectionKind::kSign;
    rules.topic_rules.push_back(rule);
  }
  return rules;
}

namespace {
const char* Bool(bool b) { return b ? "true" : "false"; }
}  // namespace

std::string GovernanceXml(const GovernanceRules& rules) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
      << DomainsXml(rules.domain, 6)
      << "      <allow_unauthenticated_participants>" << Bool(rules.allow_unauthenticated_participants)
      << "</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>" << Bool(rules.enable_join_access_control) << "</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << ProtectionKindName(rules.discovery_protection) << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>" << ProtectionKindName(rules.liveliness_protection) << "</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>" << ProtectionKindName(rules.rtps_protection) << "</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n";
  for (const TopicRule& rule : rules.topic_rules) {
    RequirePlainXmlText(rule.topic_expression, "topic expression");
    out << "        <topic_rule>\n"
        << "          <topic_expression>" << rule.topic_expression << "</topic_expression>\n"
        << "          <enable_discovery_protection>" << Bool(rule.enable_discovery_protection) << "</enable_discovery_protection>\n"
        << "          <enable_liveliness_protection>" << Bool(rule.enable_liveliness_protection) << "</enable_liveliness_protection>\n"
        << "          <enable_read_access_control>" << Bool(rule.enable_read_access_control) << "</enable_read_access_control>\n"
        << "          <enable_write_access_control>" << Bool(rule.enable_write_access_control) << "</enable_write_access_control>\n"
        << "          <metadata_protection_kind>" << ProtectionKindName(rule.metadata_protection) << "</metadata_protection_kind>\n"
        << "          <data_protection_kind>" << ProtectionKindName(rule.data_protection) << "</data_protection_kind>\n"
        << "        </topic_rule>\n";
  }
  out << "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
  return out.str();
}

}  // namespace skyshield::security
