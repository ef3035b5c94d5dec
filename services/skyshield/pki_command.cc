#include "pki_command.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "exit_codes.h"
#include "security/identity_files_check.h"
#include "security/permissions_document.h"
#include "security/pki_directory.h"
#include "security/pki_layout.h"
#include "util/input_error.h"

namespace skyshield::cli {

int RunPkiInit(const PkiInitOptions& options, std::ostream& out, std::ostream& err) {
  security::PkiDirectoryOptions pki;
  pki.drone_id = options.drone_id;
  pki.domain = options.domain;
  pki.days = options.days;
  std::vector<std::string> identities;
  try {
    identities = security::WritePkiDirectory(options.dir, pki);
    // What every process will check at start-up, checked once here.
    for (const std::string& identity : identities) {
      security::CheckIdentityFiles(security::IdentityFilesIn(options.dir, identity), std::chrono::system_clock::now());
    }
  } catch (const util::BadInput& e) {
    err << "skyshield pki init: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    err << "skyshield pki init: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "skyshield pki init: " << e.what() << '\n';
    return kExitFailure;
  }
  const auto not_after = pki.now + std::chrono::hours(24) * options.days;
  out << nlohmann::json{{"dir", std::filesystem::absolute(options.dir).lexically_normal().string()},
                        {"ca", security::CaCertificatePath(options.dir)},
                        {"ca_private_key", security::CaPrivateKeyPath(options.dir)},
                        {"identities", identities},
                        {"drone_id", options.drone_id},
                        {"domain", options.domain ? nlohmann::json(*options.domain) : nlohmann::json("0-232")},
                        {"not_after_utc", security::PermissionsTime(not_after)}}
             .dump()
      << '\n';
  return kExitOk;
}

void AddPkiCommand(CLI::App& app) {
  CLI::App* pki = app.add_subcommand("pki", "DDS Security files: a CA, one identity per service and tool, signed governance and permissions");
  pki->require_subcommand(1);
  auto options = std::make_shared<PkiInitOptions>();
  CLI::App* init = pki->add_subcommand("init", "Create a new PKI directory (never overwrites a CA)");
  init->add_option("DIR", options->dir, "directory to write (README \"Security\": its layout)")->required();
  init->add_option("--drone-id", options->drone_id, "drone the identities serve (their subjects CN=<identity>.<drone>)")
      ->capture_default_str()
      ->check([](const std::string& id) { return id.empty() || id.size() > 64 ? std::string("1 to 64 characters") : std::string(); });
  init->add_option("--domain", options->domain, "the one DDS domain allowed (default: every domain, 0-232)")->check(CLI::Range(0, 232));
  init->add_option("--days", options->days, "validity of the CA, the certificates and the grants, in days")
      ->capture_default_str()
      ->check(CLI::Range(1, 36500));
  init->callback([options]() { throw CLI::RuntimeError(RunPkiInit(*options, std::cout, std::cerr)); });
}

}  // namespace skyshield::cli
