// skyshield: the operator's command-line tool. main only parses arguments and dispatches; each subcommand
// lives in its own <name>_command.cc.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "dlu_command.h"
#include "exit_codes.h"
#include "experiment_command.h"
#include "fly_command.h"
#include "identify_command.h"
#include "pki_command.h"
#include "radio_command.h"
#include "sim_copter_command.h"
#include "record_command.h"
#include "report_command.h"
#include "replay_command.h"
#include "stop_request.h"
#include "top_command.h"
#include "up_command.h"
#include "verify_command.h"

#ifndef SKYSHIELD_VERSION
#define SKYSHIELD_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Skyshield: shielded online learning of a drone position controller"};
  app.set_version_flag("--version", SKYSHIELD_VERSION);
  app.require_subcommand(1);
  skyshield::cli::AddVerifyCommand(app);
  skyshield::cli::AddDluCommand(app);
  skyshield::cli::AddRecordCommand(app);
  skyshield::cli::AddReplayCommand(app);
  skyshield::cli::AddTopCommand(app);
  skyshield::cli::AddUpCommand(app);
  skyshield::cli::AddFlyCommand(app);
  skyshield::cli::AddExperimentCommand(app);
  skyshield::cli::AddReportCommand(app);
  skyshield::cli::AddIdentifyCommand(app);
  skyshield::cli::AddPkiCommand(app);
  skyshield::cli::AddRadioCommands(app);
  skyshield::cli::AddSimCopterCommand(app);
  // A first word that is no option and no command is named, with the commands there are (CLI11 alone would
  // only say that a command is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* command : app.get_subcommands({})) {
      known = known || command->check_name(word);
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    if (!known) {
      std::cerr << "skyshield: unknown command '" << word << "' (commands: " << names << "; see skyshield --help)\n";
      return skyshield::cli::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    skyshield::cli::ExitByTheStopSignal();  // a Ctrl-C that stopped `up`, `fly` or `experiment` ends a calling script too
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? skyshield::cli::kExitOk : skyshield::cli::kExitBadInput;
  }
  return skyshield::cli::kExitOk;
}
