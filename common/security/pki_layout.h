#pragma once

#include <string>

namespace skyshield::security {

/// The files one participant hands to Fast DDS's security plugins (absolute paths).
struct IdentityFiles {
  std::string identity_ca;           ///< the CA that issued every identity certificate (PKI-DH)
  std::string identity_certificate;  ///< this identity's certificate (PEM)
  std::string private_key;           ///< this identity's private key (PEM)
  std::string permissions_ca;        ///< the CA that signed the governance and every permissions document
  std::string governance;            ///< the signed governance document (S/MIME)
  std::string permissions;           ///< this identity's signed permissions document (S/MIME)
};

/// The layout `skyshield pki init DIR` writes and `--security DIR` reads (README "Security"):
///
///     DIR/ca/cert.pem                 the CA certificate: identity CA and permissions CA
///     DIR/ca/key.pem                  the CA's private key (only `pki init` reads it; keep it off the drones)
///     DIR/governance.xml, .p7s        the governance, as text and signed
///     DIR/<identity>/cert.pem         the identity's certificate, subject CN=<identity>.<drone>, O=Skyshield, C=ZZ
///     DIR/<identity>/key.pem          its private key
///     DIR/<identity>/permissions.xml, permissions.p7s   its permissions, as text and signed
///
/// Paths are made absolute (Fast DDS takes file:// URIs of absolute paths).
/// @throws std::invalid_argument if `dir` or `identity` is empty.
IdentityFiles IdentityFilesIn(const std::string& dir, const std::string& identity);

/// DIR/ca/cert.pem and DIR/ca/key.pem, absolute.
std::string CaCertificatePath(const std::string& dir);
std::string CaPrivateKeyPath(const std::string& dir);
/// DIR/governance.xml, DIR/<identity>/permissions.xml: the unsigned texts, for reading.
std::string GovernanceTextPath(const std::string& dir);
std::string PermissionsTextPath(const std::string& dir, const std::string& identity);

/// "file://" + the absolute path (what the dds.sec.* properties take).
std::string FileUri(const std::string& absolute_path);

/// The certificate subject of an identity, in RFC 2253 order: "CN=<identity>.<drone_id>, O=Skyshield, C=ZZ".
std::string SubjectNameFor(const std::string& identity, const std::string& drone_id);

}  // namespace skyshield::security
