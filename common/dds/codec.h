#pragma once

#include <cstddef>
#include <string>

#include "dds/msg/skyshield.h"
#include "loop/loop_messages.h"

// Conversions between the IDL types (generated into the build tree) and the DDS-free loop samples. Decoding
// never validates: pass the result through loop::Check* before use.

namespace skyshield::dds {

/// The bounds of idl/skyshield.idl's strings and sequences (the same as loop::SampleLimits). Encode keeps a
/// sample inside them: free text (a command's reason, a health detail, a scenario name) is cut at the bound
/// (BoundedText); a key longer than its bound, or a world with more obstacles or vertices, is refused with
/// std::invalid_argument (cutting would change what the sample means).
inline constexpr size_t kDroneIdBound = 64;
inline constexpr size_t kServiceBound = 64;
inline constexpr size_t kReasonBound = 64;
inline constexpr size_t kScenarioNameBound = 128;
inline constexpr size_t kDetailBound = 1024;
inline constexpr size_t kObstaclesBound = 256;
inline constexpr size_t kPolygonVerticesBound = 64;

/// `text` if it fits `bound` bytes, else its first bytes (cut at a UTF-8 character boundary) and "...", within
/// `bound`.
std::string BoundedText(const std::string& text, size_t bound);
/// `key` itself. @throws std::invalid_argument if it is longer than `bound` (`what` names it).
const std::string& BoundedKey(const std::string& key, size_t bound, const char* what);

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
msg::MocapPose Encode(const loop::MocapPoseSample& s);
loop::MocapPoseSample Decode(const msg::MocapPose& m);

/// Nanoseconds of CLOCK_REALTIME, the stamp of every published sample.
int64_t NowNs();

}  // namespace skyshield::dds
