#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "security/governance_document.h"

namespace skyshield::security {

/// What `skyshield pki init` makes.
struct PkiDirectoryOptions {
  std::string drone_id = "cf1";  ///< the drone the identities serve: their subjects are CN=<identity>.<drone_id>
  DomainSelection domain;        ///< the DDS domain the governance and permissions cover; nothing: 0–232
  int days = 365;                ///< validity of the CA, the certificates and the grants, from `now`
  std::chrono::system_clock::time_point now = std::chrono::system_clock::now();
};

/// Writes a whole PKI into `dir` in the layout of pki_layout.h: a CA (one key pair, both identity CA and
/// permissions CA), for each identity of the least-privilege table (LeastPrivilegeGrants) a certificate, its
/// private key (mode 0600) and its signed permissions, and the signed governance (SkyshieldGovernance). Returns
/// the identities written.
/// @throws util::InputError if `dir` already holds a CA key (a CA is never overwritten) or cannot be written.
/// @throws std::invalid_argument for an empty drone id, days < 1, or a domain outside 0–232.
std::vector<std::string> WritePkiDirectory(const std::string& dir, const PkiDirectoryOptions& options);

/// Writes `text` to `path` (creating its directory), with mode 0600 when `secret`, else 0644.
/// @throws util::InputError if it cannot be written.
void WriteTextFile(const std::string& path, const std::string& text, bool secret);

}  // namespace skyshield::security
