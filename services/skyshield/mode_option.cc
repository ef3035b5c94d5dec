#include "mode_option.h"

namespace skyshield::cli {

CLI::Option* AddShieldModeOption(CLI::App& command, std::optional<config::ShieldMode>& mode, const std::string& help) {
  return command
      .add_option_function<std::string>(
          "--mode", [&mode](const std::string& name) { mode = config::ParseShieldMode(name); }, help)
      ->check(CLI::IsMember(config::ShieldModeNames()))
      ->type_name("restrictive|learned|fixed_box|learned_calibrated");
}

}  // namespace skyshield::cli
