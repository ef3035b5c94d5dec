#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "security/permissions_document.h"

namespace skyshield::security {

/// A certificate and its private key, both PEM (the key PKCS#8, unencrypted).
struct PemIdentity {
  std::string certificate_pem;
  std::string private_key_pem;
};

/// A self-signed CA on a fresh ECDSA P-256 (prime256v1) key, subject "CN=<common_name>, O=Skyshield, C=ZZ",
/// SHA-256 signature, basicConstraints CA:TRUE and keyUsage keyCertSign, cRLSign and digitalSignature (it also
/// signs the governance and permissions documents, which S/MIME verification checks).
/// @throws std::invalid_argument for an empty common name or an empty window.
/// @throws std::runtime_error if OpenSSL fails (its reason in the message).
PemIdentity MakeCertificateAuthority(const std::string& common_name, const Validity& validity);

/// A certificate for `common_name` (subject "CN=<common_name>, O=Skyshield, C=ZZ") on a fresh ECDSA P-256 key,
/// issued and signed (SHA-256) by `ca`, not a CA itself, with that serial number.
/// @throws std::invalid_argument for an empty common name or an empty window; std::runtime_error if `ca` does
///         not parse or OpenSSL fails.
PemIdentity IssueCertificate(const PemIdentity& ca, const std::string& common_name, const Validity& validity,
                             uint64_t serial);

/// `document` signed by `signer` as S/MIME clear-signed text (multipart/signed, detached PKCS#7, the signer's
/// certificate included, the content as text/plain): what `openssl smime -sign -text` writes and Fast DDS's
/// Access-Permissions plugin reads.
/// @throws std::runtime_error if `signer` does not parse or OpenSSL fails.
std::string SignSmime(const PemIdentity& signer, const std::string& document);

/// The reason `certificate_pem` is not a valid certificate issued by `ca_pem` at `now` (not PEM, expired, not
/// yet valid, not signed by that CA, the CA itself expired: OpenSSL's verification reason), or nothing if valid.
std::optional<std::string> CertificateProblem(const std::string& certificate_pem, const std::string& ca_pem,
                                              std::chrono::system_clock::time_point now);

/// The reason `private_key_pem` is not the private key of `certificate_pem`, or nothing.
std::optional<std::string> PrivateKeyProblem(const std::string& private_key_pem, const std::string& certificate_pem);

/// The outcome of verifying an S/MIME signed document.
struct SignedDocument {
  std::optional<std::string> problem;  ///< why it does not verify; nothing when it does
  std::string content;                 ///< the signed text, LF line ends (valid only without a problem)
};
/// Verifies `smime` (as SignSmime writes it) against the CA `ca_pem` at `now`.
SignedDocument VerifySmime(const std::string& smime, const std::string& ca_pem, std::chrono::system_clock::time_point now);

/// The subject of a PEM certificate in RFC 2253 order with ", " between parts ("CN=…, O=…, C=…").
/// @throws std::runtime_error if it does not parse.
std::string CertificateSubject(const std::string& certificate_pem);

/// The notAfter of a PEM certificate.
/// @throws std::runtime_error if it does not parse.
std::chrono::system_clock::time_point CertificateNotAfter(const std::string& certificate_pem);

}  // namespace skyshield::security
