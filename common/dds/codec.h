#pragma once

#include "dds/msg/skyshield.h"
#include "loop/loop_messages.h"

// Conversions between the IDL types (generated into the build tree) and the DDS-free loop samples. Decoding
// never validates: pass the result through loop::Check* before use.

namespace skyshield::dds {

msg::State Encode(const loop::StateSample& s);
loop::StateSample Decode(const msg::State& m);
msg::Goal Encode(const loop::GoalSample& s);
loop::GoalSample Decode(const msg::Goal& m);
msg::ActionProposal Encode(const loop::ProposalSample& s);
loop::ProposalSample Decode(const msg::ActionProposal& m);
msg::DisturbanceBounds Encode(const loop::BoundsSample& s);
loop::BoundsSample Decode(const msg::DisturbanceBounds& m);
msg::Command Encode(const loop::CommandSample& s);
loop::CommandSample Decode(const msg::Command& m);
msg::World Encode(const loop::WorldSample& s);
loop::WorldSample Decode(const msg::World& m);
msg::Truth Encode(const loop::TruthSample& s);
loop::TruthSample Decode(const msg::Truth& m);

/// Nanoseconds of CLOCK_REALTIME, the stamp of every published sample.
int64_t NowNs();

}  // namespace skyshield::dds
