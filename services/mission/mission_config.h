#pragma once

#include "config/scenario.h"
#include "mission_core.h"

namespace skyshield::mission_service {

/// The scenario's part of the mission's configuration: the flight plan and the `world` sample (the scenario's
/// name, every wall as a prism, the shield's footprint, the evaluation region). The drone id comes from the
/// command line and keeps its default here.
MissionConfig BuildMissionConfig(const config::Scenario& scenario);

}  // namespace skyshield::mission_service
