#include "security/identity_files_check.h"

#include <fstream>
#include <sstream>

#include "security/certificate_authority.h"
#include "util/file_checks.h"
#include "util/input_error.h"

namespace skyshield::security {

namespace {

std::string ReadAll(const std::string& path) {
  util::RequireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The text of the first `<element>…</element>` in `xml`, or empty.
std::string ElementText(const std::string& xml, const std::string& element) {
  const std::string open = "<" + element + ">";
  const size_t begin = xml.find(open);
  if (begin == std::string::npos) return "";
  const size_t end = xml.find("</" + element + ">", begin);
  if (end == std::string::npos) return "";
  return xml.substr(begin + open.size(), end - begin - open.size());
}

std::string WithoutSpaces(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c != ' ') out += c;
  }
  return out;
}

void CheckCa(const std::string& path, const std::string& pem, std::chrono::system_clock::time_point now) {
  if (const auto problem = CertificateProblem(pem, pem, now)) {
    throw util::InputError::ForFile(path, "not a valid CA certificate: " + *problem);
  }
}

void CheckSignedDocument(const std::string& path, const std::string& smime, const std::string& ca_path,
                         const std::string& ca_pem, std::chrono::system_clock::time_point now, std::string& content) {
  SignedDocument document = VerifySmime(smime, ca_pem, now);
  if (document.problem) throw util::InputError::ForFile(path, "not signed by the permissions CA " + ca_path + ": " + *document.problem);
  content = std::move(document.content);
}

}  // namespace

void CheckIdentityFiles(const IdentityFiles& files, std::chrono::system_clock::time_point now) {
  const std::string identity_ca = ReadAll(files.identity_ca);
  const std::string permissions_ca = ReadAll(files.permissions_ca);
  const std::string certificate = ReadAll(files.identity_certificate);
  const std::string private_key = ReadAll(files.private_key);
  const std::string governance = ReadAll(files.governance);
  const std::string permissions = ReadAll(files.permissions);

  CheckCa(files.identity_ca, identity_ca, now);
  if (files.permissions_ca != files.identity_ca) CheckCa(files.permissions_ca, permissions_ca, now);
  if (const auto problem = CertificateProblem(certificate, identity_ca, now)) {
    std::string window;
    try {
      window = " (notAfter " + PermissionsTime(CertificateNotAfter(certificate)) + " UTC)";
    } catch (const std::runtime_error&) {
    }
    throw util::InputError::ForFile(files.identity_certificate, *problem + window + ", against the identity CA " + files.identity_ca);
  }
  if (const auto problem = PrivateKeyProblem(private_key, certificate)) {
    throw util::InputError::ForFile(files.private_key, *problem + " " + files.identity_certificate);
  }
  std::string text;
  CheckSignedDocument(files.governance, governance, files.permissions_ca, permissions_ca, now, text);
  CheckSignedDocument(files.permissions, permissions, files.permissions_ca, permissions_ca, now, text);

  const std::string granted = ElementText(text, "subject_name");
  const std::string subject = CertificateSubject(certificate);
  if (WithoutSpaces(granted) != WithoutSpaces(subject)) {
    throw util::InputError::ForFile(files.permissions, "grants subject '" + granted + "', but " + files.identity_certificate +
                                                           " is '" + subject + "'");
  }
  const std::string stamp = PermissionsTime(now);
  const std::string not_before = ElementText(text, "not_before");
  const std::string not_after = ElementText(text, "not_after");
  if (not_after.empty() || not_after <= stamp) {
    throw util::InputError::ForFile(files.permissions, "grant expired (not_after " + not_after + " UTC)");
  }
  if (not_before.empty() || not_before > stamp) {
    throw util::InputError::ForFile(files.permissions, "grant not yet valid (not_before " + not_before + " UTC)");
  }
}

}  // namespace skyshield::security
