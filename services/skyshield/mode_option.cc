#include "mode_option.h"

namespace skyshield::cli {

CLI::Option* AddShieldModeOption(CLI::App& command, std::optional<config::ShieldMode>& mode, const std::string& help) {
  return command
      .add_option_function<std::string>(
          "--mode", [&mode](const std::string& name) { mode = config::ParseShieldMode(name); }, help)
      ->check(CLI::IsMember({"learned", "restrictive", "fixed_box"}))
      ->type_name("learned|restrictive|fixed_box");
}

}  // namespace skyshield::cli
