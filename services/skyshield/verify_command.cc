#include "verify_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "exit_codes.h"
#include "util/file_checks.h"
#include "util/input_error.h"
#include "util/json_fields.h"
#include "verify_case.h"

namespace skyshield::cli {
namespace {

struct VerifyOptions {
  std::string input = "-";
  bool batch = false;
};

// One case from text: its verdict on stdout, or the error on stderr (and a JSON error line on stdout in batch
// mode, so that output lines stay aligned with input lines). Returns false on malformed input.
bool EvaluateText(const std::string& text, const std::string& where, bool batch) {
  std::string error;
  try {
    const nlohmann::json document = nlohmann::json::parse(text);
    std::cout << EvaluateVerifyCase(ParseVerifyCase(document)).dump() << '\n';
    return true;
  } catch (const nlohmann::json::parse_error& e) {
    error = util::DescribeJsonSyntaxError(e);
  } catch (const util::InputError& e) {
    error = e.what();
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::cerr << "skyshield verify: " << where << ": " << error << '\n';
  if (batch) std::cout << nlohmann::json{{"error", where + ": " + error}}.dump() << '\n';
  return false;
}

int RunVerify(const VerifyOptions& options) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (options.input != "-") {
    try {
      util::RequireReadableFile(options.input);
    } catch (const util::InputError& e) {
      std::cerr << "skyshield verify: " << e.what() << '\n';
      return kExitBadInput;
    }
    file.open(options.input);
    in = &file;
  } else if (isatty(STDIN_FILENO)) {
    std::cerr << "skyshield verify: reading " << (options.batch ? "JSON lines" : "a JSON case")
              << " from standard input (end with Ctrl-D; a file name reads that file, see --help)\n";
  }
  const std::string name = options.input == "-" ? "<stdin>" : options.input;
  if (!options.batch) {
    std::stringstream text;
    text << in->rdbuf();
    return EvaluateText(text.str(), name, false) ? kExitOk : kExitBadInput;
  }
  bool all_ok = true;
  std::string line;
  for (size_t line_number = 1; std::getline(*in, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    all_ok = EvaluateText(line, name + ":" + std::to_string(line_number), true) && all_ok;
  }
  return all_ok ? kExitOk : kExitBadInput;
}

}  // namespace

void AddVerifyCommand(CLI::App& app) {
  auto options = std::make_shared<VerifyOptions>();
  CLI::App* verify = app.add_subcommand("verify", "Check one state-action pair (or JSON lines) with the shield offline");
  verify->add_option("input", options->input, "JSON case file; '-' or none: standard input")->capture_default_str();
  verify->add_flag("--batch", options->batch, "input is JSON lines, one case per line, one verdict per line");
  verify->callback([options]() { throw CLI::RuntimeError(RunVerify(*options)); });
}

}  // namespace skyshield::cli
