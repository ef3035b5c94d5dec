#include "security/pki_directory.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "security/access_table.h"
#include "security/certificate_authority.h"
#include "security/permissions_document.h"
#include "security/pki_layout.h"
#include "util/input_error.h"

namespace skyshield::security {

namespace fs = std::filesystem;

void WriteTextFile(const std::string& path, const std::string& text, bool secret) {
  std::error_code error;
  fs::create_directories(fs::path(path).parent_path(), error);
  if (error) throw util::InputError::ForFile(fs::path(path).parent_path().string(), "cannot be created: " + error.message());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw util::InputError::ForFile(path, "cannot be written");
  }
  const fs::perms mode = secret ? fs::perms::owner_read | fs::perms::owner_write
                                : fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read;
  fs::permissions(path, mode, fs::perm_options::replace, error);
  if (error) throw util::InputError::ForFile(path, "cannot set its mode: " + error.message());
}

std::vector<std::string> WritePkiDirectory(const std::string& dir, const PkiDirectoryOptions& options) {
  if (options.drone_id.empty()) throw std::invalid_argument("drone id is empty");
  if (options.days < 1) throw std::invalid_argument("days must be >= 1, got " + std::to_string(options.days));
  if (fs::exists(CaPrivateKeyPath(dir))) {
    throw util::InputError::ForFile(CaPrivateKeyPath(dir), "a CA exists already (never overwritten; choose another directory)");
  }
  const Validity validity{options.now - std::chrono::minutes(5), options.now + std::chrono::hours(24) * options.days};
  const PemIdentity ca = MakeCertificateAuthority("Skyshield CA " + options.drone_id, validity);

  const std::string governance = GovernanceXml(SkyshieldGovernance(options.domain));
  // The CA key first: if anything below fails, a second run refuses to overwrite it rather than mint a second CA.
  WriteTextFile(CaPrivateKeyPath(dir), ca.private_key_pem, true);
  WriteTextFile(CaCertificatePath(dir), ca.certificate_pem, false);
  WriteTextFile(GovernanceTextPath(dir), governance, false);
  const IdentityFiles any = IdentityFilesIn(dir, "any");
  WriteTextFile(any.governance, SignSmime(ca, governance), false);

  std::vector<std::string> written;
  uint64_t serial = 2;
  for (const TopicGrant& grant : LeastPrivilegeGrants()) {
    const IdentityFiles files = IdentityFilesIn(dir, grant.identity);
    const PemIdentity identity = IssueCertificate(ca, grant.identity + "." + options.drone_id, validity, serial++);
    const std::string permissions = PermissionsXml(grant, CertificateSubject(identity.certificate_pem), validity, options.domain);
    WriteTextFile(files.private_key, identity.private_key_pem, true);
    WriteTextFile(files.identity_certificate, identity.certificate_pem, false);
    WriteTextFile(PermissionsTextPath(dir, grant.identity), permissions, false);
    WriteTextFile(files.permissions, SignSmime(ca, permissions), false);
    written.push_back(grant.identity);
  }
  return written;
}

}  // namespace skyshield::security
