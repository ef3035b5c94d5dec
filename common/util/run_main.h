#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace skyshield::util {

/// Exit codes of every executable of the project (README "Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   ///< the job ran and failed (a DDS entity, a checkpoint, a crash)
inline constexpr int kExitBadInput = 2;  ///< bad input: options, a scenario or config file, a case

/// The one catch-and-exit ladder of the project's mains: runs `body` and returns its exit code; an exception
/// escaping it becomes one line `<program>: <what>` on `err` and
///   - kExitBadInput for util::BadInput (util::InputError, config::ScenarioSyntaxError, …) and
///     std::invalid_argument (a library precondition on a value the user gave),
///   - kExitFailure for any other exception.
/// Never throws.
int RunMain(const std::string& program, const std::function<int()>& body, std::ostream& err);
/// As above, on std::cerr.
int RunMain(const std::string& program, const std::function<int()>& body);

}  // namespace skyshield::util
