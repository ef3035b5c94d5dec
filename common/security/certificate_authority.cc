#include "security/certificate_authority.h"

#include <memory>
#include <stdexcept>

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace skyshield::security {

namespace {

struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); }
};
template <typename T>
using Owned = std::unique_ptr<T, Free>;

/// OpenSSL's last error as text, and clears the queue.
std::string OpenSslReason() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown OpenSSL error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

[[noreturn]] void Fail(const std::string& what) { throw std::runtime_error(what + ": " + OpenSslReason()); }

Owned<BIO> MemoryOf(const std::string& text) {
  Owned<BIO> bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) Fail("BIO_new_mem_buf");
  return bio;
}

std::string TextOf(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(size));
}

Owned<X509> ParseCertificate(const std::string& pem) {
  Owned<BIO> bio = MemoryOf(pem);
  Owned<X509> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) Fail("not a PEM certificate");
  return cert;
}

Owned<EVP_PKEY> ParsePrivateKey(const std::string& pem) {
  Owned<BIO> bio = MemoryOf(pem);
  Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) Fail("not a PEM private key");
  return key;
}

Owned<EVP_PKEY> NewP256Key() {
  Owned<EVP_PKEY> key(EVP_EC_gen("P-256"));
  if (!key) Fail("EVP_EC_gen P-256");
  return key;
}

void SetSubject(X509* cert, const std::string& common_name) {
  X509_NAME* name = X509_get_subject_name(cert);
  // DER order C, O, CN: printed in RFC 2253 order (last first) as "CN=…, O=…, C=…".
  const auto add = [name](const char* field, const std::string& value) {
    if (X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0) != 1) {
      Fail(std::string("subject field ") + field);
    }
  };
  add("C", "ZZ");
  add("O", "Skyshield");
  add("CN", common_name);
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Owned<X509_EXTENSION> ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) Fail(std::string("certificate extension ") + value);
}

std::string PemOf(X509* cert) {
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out || PEM_write_bio_X509(out.get(), cert) != 1) Fail("PEM_write_bio_X509");
  return TextOf(out.get());
}

std::string PemOf(EVP_PKEY* key) {
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out || PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    Fail("PEM_write_bio_PrivateKey");
  }
  return TextOf(out.get());
}

/// A certificate for `key` with the subject and window; its issuer and signature are set by the caller.
Owned<X509> NewCertificate(EVP_PKEY* key, const std::string& common_name, const Validity& validity, uint64_t serial) {
  if (common_name.empty()) throw std::invalid_argument("certificate common name is empty");
  if (validity.not_after <= validity.not_before) throw std::invalid_argument("certificate validity window is empty");
  Owned<X509> cert(X509_new());
  if (!cert) Fail("X509_new");
  X509_set_version(cert.get(), 2);  // v3
  if (ASN1_INTEGER_set_uint64(X509_get_serialNumber(cert.get()), serial) != 1) Fail("serial number");
  if (ASN1_TIME_set(X509_getm_notBefore(cert.get()), std::chrono::system_clock::to_time_t(validity.not_before)) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(cert.get()), std::chrono::system_clock::to_time_t(validity.not_after)) == nullptr) {
    Fail("validity");
  }
  if (X509_set_pubkey(cert.get(), key) != 1) Fail("X509_set_pubkey");
  SetSubject(cert.get(), common_name);
  return cert;
}

Owned<X509_STORE> StoreWith(X509* ca) {
  Owned<X509_STORE> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) Fail("X509_STORE_add_cert");
  return store;
}

}  // namespace

PemIdentity MakeCertificateAuthority(const std::string& common_name, const Validity& validity) {
  Owned<EVP_PKEY> key = NewP256Key();
  Owned<X509> cert = NewCertificate(key.get(), common_name, validity, 1);
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(cert.get())) != 1) Fail("issuer");
  AddExtension(cert.get(), cert.get(), NID_basic_constraints, "critical,CA:TRUE");
  AddExtension(cert.get(), cert.get(), NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  AddExtension(cert.get(), cert.get(), NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), key.get(), EVP_sha256()) == 0) Fail("X509_sign");
  return {PemOf(cert.get()), PemOf(key.get())};
}

PemIdentity IssueCertificate(const PemIdentity& ca, const std::string& common_name, const Validity& validity, uint64_t serial) {
  Owned<X509> ca_cert = ParseCertificate(ca.certificate_pem);
  Owned<EVP_PKEY> ca_key = ParsePrivateKey(ca.private_key_pem);
  Owned<EVP_PKEY> key = NewP256Key();
  Owned<X509> cert = NewCertificate(key.get(), common_name, validity, serial);
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(ca_cert.get())) != 1) Fail("issuer");
  AddExtension(cert.get(), ca_cert.get(), NID_basic_constraints, "critical,CA:FALSE");
  AddExtension(cert.get(), ca_cert.get(), NID_key_usage, "critical,digitalSignature,keyAgreement");
  if (X509_sign(cert.get(), ca_key.get(), EVP_sha256()) == 0) Fail("X509_sign");
  return {PemOf(cert.get()), PemOf(key.get())};
}

std::string SignSmime(const PemIdentity& signer, const std::string& document) {
  Owned<X509> cert = ParseCertificate(signer.certificate_pem);
  Owned<EVP_PKEY> key = ParsePrivateKey(signer.private_key_pem);
  // The flags of `openssl smime -sign -text`: detached (clear-signed), text/plain content, streamed.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Owned<BIO> in = MemoryOf(document);
  Owned<PKCS7> p7(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) Fail("PKCS7_sign");
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out || SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) Fail("SMIME_write_PKCS7");
  return TextOf(out.get());
}

std::optional<std::string> CertificateProblem(const std::string& certificate_pem, const std::string& ca_pem,
                                              std::chrono::system_clock::time_point now) {
  try {
    Owned<X509> ca = ParseCertificate(ca_pem);
    Owned<X509> cert = ParseCertificate(certificate_pem);
    Owned<X509_STORE> store = StoreWith(ca.get());
    Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) Fail("X509_STORE_CTX_init");
    X509_STORE_CTX_set_time(ctx.get(), 0, std::chrono::system_clock::to_time_t(now));
    if (X509_verify_cert(ctx.get()) == 1) return std::nullopt;
    const int error = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    return std::string(X509_verify_cert_error_string(error));
  } catch (const std::runtime_error& e) {
    return std::string(e.what());
  }
}

std::optional<std::string> PrivateKeyProblem(const std::string& private_key_pem, const std::string& certificate_pem) {
  try {
    Owned<EVP_PKEY> key = ParsePrivateKey(private_key_pem);
    Owned<X509> cert = ParseCertificate(certificate_pem);
    if (X509_check_private_key(cert.get(), key.get()) == 1) return std::nullopt;
    ERR_clear_error();
    return std::string("is not the private key of the certificate");
  } catch (const std::runtime_error& e) {
    return std::string(e.what());
  }
}

SignedDocument VerifySmime(const std::string& smime, const std::string& ca_pem, std::chrono::system_clock::time_point now) {
  SignedDocument result;
  try {
    Owned<X509> ca = ParseCertificate(ca_pem);
    Owned<X509_STORE> store = StoreWith(ca.get());
    X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), std::chrono::system_clock::to_time_t(now));
    Owned<BIO> in = MemoryOf(smime);
    BIO* detached = nullptr;
    Owned<PKCS7> p7(SMIME_read_PKCS7(in.get(), &detached));
    Owned<BIO> content(detached);
    if (!p7) Fail("not an S/MIME signed document");
    if (!content) throw std::runtime_error("not a clear-signed (detached) S/MIME document");
    Owned<BIO> out(BIO_new(BIO_s_mem()));
    if (!out) Fail("BIO_new");
    if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
      Fail("signature does not verify");
    }
    // S/MIME signs canonical text (CRLF line ends): give it back as it was written.
    for (const char c : TextOf(out.get())) {
      if (c != '\r') result.content += c;
    }
  } catch (const std::runtime_error& e) {
    result.problem = e.what();
  }
  return result;
}

std::string CertificateSubject(const std::string& certificate_pem) {
  Owned<X509> cert = ParseCertificate(certificate_pem);
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (!out) Fail("BIO_new");
  const unsigned long flags = XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB;
  if (X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, flags) < 0) Fail("X509_NAME_print_ex");
  // RFC 2253 separates with "," alone; the permissions documents use ", ".
  std::string rfc2253 = TextOf(out.get());
  std::string spaced;
  for (const char c : rfc2253) {
    spaced += c;
    if (c == ',') spaced += ' ';
  }
  return spaced;
}

std::chrono::system_clock::time_point CertificateNotAfter(const std::string& certificate_pem) {
  Owned<X509> cert = ParseCertificate(certificate_pem);
  std::tm tm{};
  if (ASN1_TIME_to_tm(X509_get0_notAfter(cert.get()), &tm) != 1) Fail("notAfter");
  return std::chrono::system_clock::from_time_t(timegm(&tm));
}

}  // namespace skyshield::security
