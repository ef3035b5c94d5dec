#pragma once

#include <ostream>

#include "fly_command.h"

namespace skyshield::cli {

/// `skyshield fly --stack dds`: flies the scenario through the five services (LocalStack, i.e. what
/// `skyshield up` starts) with `skyshield record` beside them, then computes the summary from the recording
/// alone (FlightMetrics). Exit codes as RunFlyCommand: 0 completed without collision, 1 otherwise or a service
/// failed, 2 bad input.
int RunFlyThroughServices(const FlyCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace skyshield::cli
