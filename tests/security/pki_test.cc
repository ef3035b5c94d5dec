#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "security/access_table.h"
#include "security/certificate_authority.h"
#include "security/identity_files_check.h"
#include "security/pki_directory.h"
#include "security/pki_layout.h"
#include "util/input_error.h"

namespace skyshield::security {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::system_clock;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// One PKI per test in a fresh directory.
class PkiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("skyshield_pki_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    PkiDirectoryOptions options;
    options.days = 30;
    identities_ = WritePkiDirectory(dir_, options);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The message of the InputError CheckIdentityFiles throws for `identity` (empty if none).
  std::string ProblemOf(const std::string& identity, Clock::time_point now = Clock::now()) {
    try {
      CheckIdentityFiles(IdentityFilesIn(dir_, identity), now);
    } catch (const util::InputError& e) {
      return e.what();
    }
    return "";
  }

  std::string dir_;
  std::vector<std::string> identities_;
};

TEST_F(PkiTest, WritesEveryIdentityAndEachPassesTheCheck) {
  EXPECT_EQ(identities_, IdentityNames());
  for (const std::string& identity : identities_) {
    EXPECT_EQ(ProblemOf(identity), "") << identity;
    const IdentityFiles files = IdentityFilesIn(dir_, identity);
    EXPECT_EQ(CertificateSubject(Read(files.identity_certificate)), "CN=" + identity + ".cf1, O=Skyshield, C=ZZ");
    EXPECT_EQ(fs::status(files.private_key).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  }
  EXPECT_EQ(fs::status(CaPrivateKeyPath(dir_)).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(PkiTest, SignedDocumentsVerifyToTheirTextAndTheOpensslToolAgrees) {
  const IdentityFiles files = IdentityFilesIn(dir_, "policy");
  const SignedDocument permissions = VerifySmime(Read(files.permissions), Read(files.permissions_ca), Clock::now());
  ASSERT_FALSE(permissions.problem) << *permissions.problem;
  EXPECT_EQ(permissions.content, Read(PermissionsTextPath(dir_, "policy")));
  const SignedDocument governance = VerifySmime(Read(files.governance), Read(files.permissions_ca), Clock::now());
  ASSERT_FALSE(governance.problem) << *governance.problem;
  EXPECT_EQ(governance.content, Read(GovernanceTextPath(dir_)));

  if (std::system("openssl version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no openssl tool";
  const std::string verify = "openssl verify -CAfile " + files.identity_ca + " " + files.identity_certificate + " > /dev/null";
  EXPECT_EQ(std::system(verify.c_str()), 0);
  const std::string out = dir_ + "/verified.xml";
  const std::string smime = "openssl smime -verify -text -in " + files.permissions + " -CAfile " + files.permissions_ca +
                            " -out " + out + " 2> /dev/null";
  EXPECT_EQ(std::system(smime.c_str()), 0);
  std::string verified;
  for (const char c : Read(out)) {
    if (c != '\r') verified += c;  // canonical S/MIME text has CRLF line ends
  }
  EXPECT_EQ(verified, Read(PermissionsTextPath(dir_, "policy")));
}

TEST_F(PkiTest, NeverOverwritesACa) {
  EXPECT_THROW(WritePkiDirectory(dir_, PkiDirectoryOptions{}), util::InputError);
}

TEST_F(PkiTest, MissingFileIsNamed) {
  fs::remove(IdentityFilesIn(dir_, "mission").private_key);
  const std::string problem = ProblemOf("mission");
  EXPECT_NE(problem.find(IdentityFilesIn(dir_, "mission").private_key), std::string::npos) << problem;
  EXPECT_NE(problem.find("does not exist"), std::string::npos) << problem;
}

TEST_F(PkiTest, ExpiredCertificateIsNamedWithItsNotAfter) {
  const PemIdentity ca{Read(CaCertificatePath(dir_)), Read(CaPrivateKeyPath(dir_))};
  const auto past = Clock::now() - std::chrono::hours(24 * 10);
  const PemIdentity old = IssueCertificate(ca, "drone_gateway.cf1", Validity{past, past + std::chrono::hours(24)}, 99);
  const IdentityFiles files = IdentityFilesIn(dir_, "drone_gateway");
  WriteTextFile(files.identity_certificate, old.certificate_pem, false);
  WriteTextFile(files.private_key, old.private_key_pem, true);
  const std::string problem = ProblemOf("drone_gateway");
  EXPECT_NE(problem.find(files.identity_certificate + ": certificate has expired (notAfter "), std::string::npos) << problem;
  // The whole PKI expires after its days: checked at a later `now`.
  EXPECT_NE(ProblemOf("policy", Clock::now() + std::chrono::hours(24 * 31)).find("expired"), std::string::npos);
}

TEST_F(PkiTest, PermissionsSignedByAnotherCaAreNamed) {
  const auto now = Clock::now();
  const PemIdentity other = MakeCertificateAuthority("Other CA", Validity{now - std::chrono::hours(1), now + std::chrono::hours(24)});
  const IdentityFiles files = IdentityFilesIn(dir_, "safety_verifier");
  WriteTextFile(files.permissions, SignSmime(other, Read(PermissionsTextPath(dir_, "safety_verifier"))), false);
  const std::string problem = ProblemOf("safety_verifier");
  EXPECT_NE(problem.find(files.permissions + ": not signed by the permissions CA"), std::string::npos) << problem;
}

TEST_F(PkiTest, CertificateOfAnotherCaIsNamed) {
  const auto now = Clock::now();
  const PemIdentity other = MakeCertificateAuthority("Other CA", Validity{now - std::chrono::hours(1), now + std::chrono::hours(24)});
  const PemIdentity forged = IssueCertificate(other, "policy.cf1", Validity{now - std::chrono::hours(1), now + std::chrono::hours(24)}, 7);
  const IdentityFiles files = IdentityFilesIn(dir_, "policy");
  WriteTextFile(files.identity_certificate, forged.certificate_pem, false);
  WriteTextFile(files.private_key, forged.private_key_pem, true);
  EXPECT_NE(ProblemOf("policy").find(files.identity_certificate + ": unable to get local issuer certificate"), std::string::npos)
      << ProblemOf("policy");
}

TEST_F(PkiTest, KeyOfAnotherIdentityAndPermissionsOfAnotherSubjectAreNamed) {
  const IdentityFiles gateway = IdentityFilesIn(dir_, "drone_gateway");
  const IdentityFiles policy = IdentityFilesIn(dir_, "policy");
  fs::copy_file(policy.permissions, gateway.permissions, fs::copy_options::overwrite_existing);
  EXPECT_NE(ProblemOf("drone_gateway").find(gateway.permissions + ": grants subject 'CN=policy.cf1"), std::string::npos)
      << ProblemOf("drone_gateway");
  fs::copy_file(policy.private_key, gateway.private_key, fs::copy_options::overwrite_existing);
  EXPECT_NE(ProblemOf("drone_gateway").find(gateway.private_key + ": is not the private key"), std::string::npos)
      << ProblemOf("drone_gateway");
}

TEST_F(PkiTest, GarbageIsNotACertificate) {
  WriteTextFile(IdentityFilesIn(dir_, "top").identity_certificate, "hello\n", false);
  EXPECT_NE(ProblemOf("top").find("not a PEM certificate"), std::string::npos) << ProblemOf("top");
}

}  // namespace
}  // namespace skyshield::security
