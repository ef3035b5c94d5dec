#pragma once

#include "config/scenario.h"
#include "policy_core.h"

namespace skyshield::policy {

/// The scenario's part of the policy's configuration: quadrotor and U, control period, LQR weights (the
/// teacher) and the learning controller (MLP shape, action scaling from U, Adam, seeds). The rest (drone id,
/// timing mode, goal wait, checkpoint and resume paths) comes from the command line and keeps its default here.
PolicyConfig BuildPolicyConfig(const config::Scenario& scenario);

}  // namespace skyshield::policy
