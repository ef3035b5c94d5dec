#pragma once

#include <optional>
#include <string>
#include <vector>

namespace skyshield::security {

/// DDS Security 1.1 §9.4.1.2 protection kinds, as the governance document spells them.
enum class ProtectionKind { kNone, kSign, kEncrypt };
/// "NONE", "SIGN" or "ENCRYPT".
const char* ProtectionKindName(ProtectionKind kind);

/// The DDS domains a document applies to: one id, or every id 0–232 (std::nullopt).
using DomainSelection = std::optional<int>;

/// One topic rule of the governance (DDS Security 1.1 §9.4.1.2.6).
struct TopicRule {
  std::string topic_expression;           ///< a topic name or fnmatch pattern
  bool enable_discovery_protection = true;
  bool enable_liveliness_protection = true;
  bool enable_read_access_control = true;
  bool enable_write_access_control = true;
  ProtectionKind metadata_protection = ProtectionKind::kEncrypt;  ///< submessage protection
  ProtectionKind data_protection = ProtectionKind::kEncrypt;      ///< serialized payload protection
};

/// The domain rule of the governance: participant-level protection and the topic rules.
struct GovernanceRules {
  DomainSelection domain;
  bool allow_unauthenticated_participants = false;
  bool enable_join_access_control = true;
  ProtectionKind discovery_protection = ProtectionKind::kEncrypt;   ///< builtin secure discovery endpoints
  ProtectionKind liveliness_protection = ProtectionKind::kEncrypt;  ///< builtin secure liveliness endpoints
  ProtectionKind rtps_protection = ProtectionKind::kSign;           ///< every RTPS message
  std::vector<TopicRule> topic_rules;
};

/// Skyshield's governance (README "Security"): no unauthenticated participant, join access control, discovery
/// and liveliness encrypted, every RTPS message signed; every topic read- and write-access controlled and its
/// payload encrypted; the loop topics' (`LoopTopics()`) submessages encrypted, `health`'s signed. (A signed-only
/// payload does not decode in Fast DDS 2.9.1, so health's payload is encrypted too.)
GovernanceRules SkyshieldGovernance(DomainSelection domain);

/// The governance XML (DDS Security 1.1 §9.4.1.2, schema omg_shared_ca_governance.xsd, its elements in the
/// schema's order, which Fast DDS's parser requires), unsigned.
/// @throws std::invalid_argument for a domain id outside 0–232 or a topic expression that is empty or not plain
///         text (characters that XML would need escaped).
std::string GovernanceXml(const GovernanceRules& rules);

/// `<domains>` for a selection, indented by `indent` spaces (shared with the permissions document).
/// @throws std::invalid_argument for a domain id outside 0–232.
std::string DomainsXml(DomainSelection domain, int indent);

/// @throws std::invalid_argument if `text` (named `what` in the message) is empty or holds a character that XML
///         would need escaped (<, >, &, ", ') or a control character.
void RequirePlainXmlText(const std::string& text, const std::string& what);

}  // namespace skyshield::security
