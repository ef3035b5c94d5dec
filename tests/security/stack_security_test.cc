// `--security DIR` reaches every process a local stack starts, the stack's files are checked before any starts,
// and the participant properties are Fast DDS's dds.sec.* with file:// URIs of absolute paths.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dds/participant.h"
#include "security/pki_directory.h"
#include "security/pki_layout.h"
#include "skyshield/local_stack.h"
#include "skyshield/stack_security.h"
#include "util/input_error.h"

namespace skyshield::cli {
namespace {

namespace fs = std::filesystem;

class StackSecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("skyshield_stack_pki_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    security::WritePkiDirectory(dir_, security::PkiDirectoryOptions{});
    options_.scenario_path = "scenario.textproto";
    options_.log_dir = ::testing::TempDir() + "/stack_security_test_logs";
    options_.security_dir = dir_;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
  LocalStackOptions options_;
};

TEST_F(StackSecurityTest, EveryServiceGetsTheDirectory) {
  const LocalStack stack(options_);
  for (const std::string& service : options_.services) {
    const std::vector<std::string> args = stack.ServiceArgs(service);
    const auto it = std::find(args.begin(), args.end(), "--security");
    ASSERT_NE(it, args.end()) << service;
    ASSERT_NE(it + 1, args.end());
    EXPECT_EQ(*(it + 1), dir_) << service;
  }
  LocalStackOptions plain = options_;
  plain.security_dir.clear();
  const std::vector<std::string> args = LocalStack(plain).ServiceArgs("safety_verifier");
  EXPECT_EQ(std::find(args.begin(), args.end(), "--security"), args.end());
}

TEST_F(StackSecurityTest, ChecksTheIdentitiesStartedHereAndTheRecorders) {
  EXPECT_NO_THROW(CheckStackSecurityFiles(options_));
  fs::remove(security::IdentityFilesIn(dir_, "record").private_key);
  EXPECT_NO_THROW(CheckStackSecurityFiles(options_));  // no recorder
  options_.record_path = "/tmp/flight.skyrec";
  try {
    CheckStackSecurityFiles(options_);
    FAIL() << "a missing key of the recorder passed";
  } catch (const util::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(security::IdentityFilesIn(dir_, "record").private_key), std::string::npos) << e.what();
  }
  options_.record_path.clear();
  fs::remove(security::IdentityFilesIn(dir_, "mission").identity_certificate);
  options_.run_here = {"safety_verifier"};
  EXPECT_NO_THROW(CheckStackSecurityFiles(options_));  // the mission runs elsewhere
  options_.run_here.clear();
  EXPECT_THROW(CheckStackSecurityFiles(options_), util::InputError);
}

TEST(SecurityProperties, BuiltinPluginsWithFileUris) {
  const security::IdentityFiles files = security::IdentityFilesIn("/etc/skyshield/pki", "policy");
  const auto properties = dds::SecurityProperties(files);
  ASSERT_EQ(properties.size(), 9u);
  for (const auto& [key, value] : properties) {
    EXPECT_EQ(key.rfind("dds.sec.", 0), 0u) << key;
    if (key.find("builtin.") != std::string::npos && key.find(".plugin") == std::string::npos) {
      EXPECT_EQ(value.rfind("file:///etc/skyshield/pki/", 0), 0u) << key << " = " << value;
    }
  }
  EXPECT_EQ(properties.front(), (std::pair<std::string, std::string>{"dds.sec.auth.plugin", "builtin.PKI-DH"}));
  EXPECT_EQ(properties.back(), (std::pair<std::string, std::string>{"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}));
  EXPECT_NE(std::find(properties.begin(), properties.end(),
                      std::pair<std::string, std::string>{"dds.sec.access.builtin.Access-Permissions.permissions",
                                                          "file:///etc/skyshield/pki/policy/permissions.p7s"}),
            properties.end());
}

}  // namespace
}  // namespace skyshield::cli
