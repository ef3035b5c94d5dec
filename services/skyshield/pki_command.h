#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace skyshield::cli {

struct PkiInitOptions {
  std::string dir;               ///< the directory to create (README "Security": its layout)
  std::string drone_id = "cf1";  ///< subjects CN=<identity>.<drone_id>
  std::optional<int> domain;     ///< the one domain the governance and permissions allow (default: 0–232)
  int days = 365;                ///< validity of the CA, certificates and grants
};

/// `skyshield pki init DIR`: writes a CA, a certificate, key and signed permissions for each identity of the
/// least-privilege table and the signed governance (security::WritePkiDirectory), then checks each identity's
/// files as a process would at start-up. Prints one JSON line: the directory, the identities, the domain and the
/// validity's end. Exit codes: 0 written; 2 bad options or a directory that already holds a CA (never
/// overwritten) or cannot be written, one line on `err`; 1 an OpenSSL failure.
int RunPkiInit(const PkiInitOptions& options, std::ostream& out, std::ostream& err);

/// `skyshield pki init DIR [--drone-id cf1] [--domain D] [--days N]`.
void AddPkiCommand(CLI::App& app);

}  // namespace skyshield::cli
