#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "loop/loop_messages.h"

namespace skyshield::loop {

/// Plausibility limits for samples crossing the network. Anything outside is rejected (and counted), never
/// used: a state 10 km away or a 1 km/s velocity is a corrupted or hostile sample, not a flight.
struct SampleLimits {
  double max_abs_position_m = 1000.0;
  double max_abs_velocity_mps = 100.0;
  double max_abs_angle_rad = 3.5;
  double max_abs_disturbance = 100.0;  ///< per-step bound magnitude (m or m/s per step)
  double max_position_std_m = 1.0;     ///< the state's position estimate standard deviation
  size_t max_drone_id_length = 64;
  size_t max_obstacles = 256;
  size_t max_polygon_vertices = 64;
};

/// Each Check* returns std::nullopt for a valid sample of drone `drone_id`, else a short reason
/// ("wrong drone 'cf2'", "non-finite position", ...). They never throw.
std::optional<std::string> CheckState(const StateSample& s, const std::string& drone_id, const SampleLimits& limits = {});
std::optional<std::string> CheckGoal(const GoalSample& s, const std::string& drone_id, const SampleLimits& limits = {});
std::optional<std::string> CheckProposal(const ProposalSample& s, const std::string& drone_id, const SampleLimits& limits = {});
std::optional<std::string> CheckBounds(const BoundsSample& s, const std::string& drone_id, const SampleLimits& limits = {});
/// Also rejects a command outside the absolute input box [u_lower, u_upper] (with 1e-9 slack).
std::optional<std::string> CheckCommand(const CommandSample& s, const std::string& drone_id, const dynamics::Input& u_lower,
                                        const dynamics::Input& u_upper, const SampleLimits& limits = {});
std::optional<std::string> CheckWorld(const WorldSample& s, const std::string& drone_id, const SampleLimits& limits = {});
std::optional<std::string> CheckTruth(const TruthSample& s, const std::string& drone_id, const SampleLimits& limits = {});

/// Accepts strictly increasing sequence numbers: a repeated or older seq (a replay, a duplicate, a late
/// sample) is refused. Optionally accepts an exact repeat (idempotent re-delivery) as "repeated" so the
/// caller can drop it silently.
class SequenceGate {
 public:
  enum class Result { kAccepted, kRepeated, kStale };
  Result Offer(uint64_t seq);
  std::optional<uint64_t> last() const { return last_; }
  void Reset() { last_.reset(); }

 private:
  std::optional<uint64_t> last_;
};

class RejectionCounter;

/// The common gate of every service for `state`: CheckState, then the sequence gate (a repeated or older seq is
/// a replay or a late duplicate). Returns true for a state to use; otherwise counts the rejection under "state".
bool AcceptState(const StateSample& state, const std::string& drone_id, SequenceGate& gate, RejectionCounter& rejections);

/// Counts rejected samples by topic and reason, for the `health` topic.
class RejectionCounter {
 public:
  void Count(const std::string& topic, const std::string& reason);
  uint64_t total() const { return total_; }
  uint64_t count(const std::string& topic) const;
  /// "state: 3 (wrong drone 'x'), command: 1 (stale seq)": the latest reason per topic.
  std::string Summary() const;

 private:
  struct Entry {
    uint64_t count = 0;
    std::string last_reason;
  };
  std::map<std::string, Entry> by_topic_;
  uint64_t total_ = 0;
};

}  // namespace skyshield::loop
