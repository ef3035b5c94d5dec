#pragma once

#include "util/run_main.h"

// The CLI's exit codes are the project's (util/run_main.h): 0 done, 1 the job ran and failed, 2 bad input.

namespace skyshield::cli {

using util::kExitBadInput;
using util::kExitFailure;
using util::kExitOk;

}  // namespace skyshield::cli
