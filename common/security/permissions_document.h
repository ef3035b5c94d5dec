#pragma once

#include <chrono>
#include <string>

#include "security/access_table.h"
#include "security/governance_document.h"

namespace skyshield::security {

/// The time window of a certificate or grant.
struct Validity {
  std::chrono::system_clock::time_point not_before;
  std::chrono::system_clock::time_point not_after;
};

/// "YYYY-MM-DDThh:mm:ss" in UTC: the permissions document's time format (DDS Security 1.1 §9.4.1.3.2.2).
std::string PermissionsTime(std::chrono::system_clock::time_point t);

/// The permissions XML of one identity (DDS Security 1.1 §9.4.1.3, schema omg_shared_ca_permissions.xsd),
/// unsigned: one grant named after the identity for the certificate subject `subject_name` (RFC 2253, e.g.
/// "CN=policy.cf1, O=Skyshield, C=ZZ"), valid in `validity`, allowing exactly the grant's publish and subscribe
/// topics in `domain`; everything else DENY.
/// @throws std::invalid_argument for an empty or non-plain subject name or topic, a domain outside 0–232, or
///         not_after not after not_before.
std::string PermissionsXml(const TopicGrant& grant, const std::string& subject_name, const Validity& validity,
                           DomainSelection domain);

}  // namespace skyshield::security
