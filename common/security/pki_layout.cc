#include "security/pki_layout.h"

#include <filesystem>
#include <stdexcept>

namespace skyshield::security {

namespace {

std::string Absolute(const std::string& dir) {
  if (dir.empty()) throw std::invalid_argument("security directory is empty");
  return std::filesystem::absolute(dir).lexically_normal().string();
}

std::string Join(const std::string& dir, const std::string& a, const std::string& b = "") {
  std::filesystem::path p = std::filesystem::path(Absolute(dir)) / a;
  if (!b.empty()) p /= b;
  return p.string();
}

}  // namespace

std::string CaCertificatePath(const std::string& dir) { return Join(dir, "ca", "cert.pem"); }
std::string CaPrivateKeyPath(const std::string& dir) { return Join(dir, "ca", "key.pem"); }
std::string GovernanceTextPath(const std::string& dir) { return Join(dir, "governance.xml"); }
std::string PermissionsTextPath(const std::string& dir, const std::string& identity) {
  return Join(dir, identity, "permissions.xml");
}

IdentityFiles IdentityFilesIn(const std::string& dir, const std::string& identity) {
  if (identity.empty()) throw std::invalid_argument("identity name is empty");
  IdentityFiles files;
  files.identity_ca = CaCertificatePath(dir);
  files.permissions_ca = files.identity_ca;
  files.identity_certificate = Join(dir, identity, "cert.pem");
  files.private_key = Join(dir, identity, "key.pem");
  files.governance = Join(dir, "governance.p7s");
  files.permissions = Join(dir, identity, "permissions.p7s");
  return files;
}

std::string FileUri(const std::string& absolute_path) { return "file://" + absolute_path; }

std::string SubjectNameFor(const std::string& identity, const std::string& drone_id) {
  return "CN=" + identity + "." + drone_id + ", O=Skyshield, C=ZZ";
}

}  // namespace skyshield::security
