#pragma once

#include "local_stack.h"

namespace skyshield::cli {

/// With options.security_dir set, checks the security files of every process the stack will start here (the
/// services of run_here, or all of them, and the recorder's "record" identity when it records) before any starts,
/// so that `up`, `fly` and `experiment` fail with the file's name rather than with a service's exit.
/// @throws util::InputError naming the first bad file (dds::CheckedSecurityFiles).
void CheckStackSecurityFiles(const LocalStackOptions& options);

}  // namespace skyshield::cli
