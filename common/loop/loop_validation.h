#pragma once

#include <array>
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
  double max_quaternion_norm_error = 1e-3;  ///< | ||q|| - 1 | of a mocap pose's attitude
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
/// A mocap pose: finite, each position axis within max_abs_position_m, the quaternion of norm 1 within
/// max_quaternion_norm_error (a bridge sends unit quaternions; anything else is corrupt, not a rotation).
std::optional<std::string> CheckMocapPose(const MocapPoseSample& s, const std::string& drone_id, const SampleLimits& limits = {});

/// Accepts increasing sequence numbers within a bounded forward jump, so that one sample with a huge seq (2⁶³,
/// hostile or corrupt) cannot latch the gate and lock out the real stream; a repeated or older seq (a replay, a
/// duplicate, a late sample) is refused. With times given (a state's sim_time_s), a seq that advances must
/// come with a time that advances too.
///
/// Re-synchronisation: a stream that truly moved (the gateway's after a partition longer than the jump, or a
/// restarted one from 0) is taken up once `resync_after` consecutive refused samples form a stream of their own
/// (each seq one above the previous refused one, times increasing); the gate then continues from there.
class SequenceGate {
 public:
  enum class Result {
    kAccepted,
    kRepeated,      ///< the last accepted seq again
    kStale,         ///< below the last accepted seq
    kJump,          ///< more than max_forward_jump above it
    kTimeBackward,  ///< a later seq whose time does not advance
  };
  struct Options {
    uint64_t max_forward_jump = 10;  ///< steps (0.2 s at 50 Hz); ≥ 1
    int resync_after = 3;            ///< consecutive samples of a new stream to take it up; ≥ 1
  };
  SequenceGate() = default;
  /// @throws std::invalid_argument if max_forward_jump < 1 or resync_after < 1.
  explicit SequenceGate(Options options);

  /// `time` (s, finite) when the stream carries one; std::nullopt otherwise.
  Result Offer(uint64_t seq, std::optional<double> time = std::nullopt);
  std::optional<uint64_t> last() const { return last_; }
  /// How often the gate took up a new stream.
  uint64_t resynchronisations() const { return resyncs_; }
  void Reset();

 private:
  /// A refused sample: counts it toward a new stream; true once that stream is taken up.
  bool CountTowardNewStream(uint64_t seq, std::optional<double> time);

  Options options_;
  std::optional<uint64_t> last_;
  std::optional<double> last_time_;
  std::optional<uint64_t> candidate_;       ///< the last refused seq
  std::optional<double> candidate_time_;
  int candidate_run_ = 0;
  uint64_t resyncs_ = 0;
};

/// "repeated seq", "stale seq", "seq jump", "time does not advance with seq" (empty for kAccepted).
const char* RejectionReason(SequenceGate::Result result);

/// The DDS writer of a sample (the 16 bytes of its GUID), all zero when unknown.
using WriterId = std::array<uint8_t, 16>;

/// One writer per stream: accepts samples from the first writer heard and refuses every other writer's while
/// that one is alive, i.e. was heard within `silence_steps` steps of the caller's clock (a step counter). A
/// writer silent for longer is taken to be gone (a restarted service) and the next writer heard takes over. The
/// mission's goals use it at the gateway and the verifier: a second participant cannot steer or end the plan
/// while the mission lives.
class SingleWriterGate {
 public:
  /// @throws std::invalid_argument if silence_steps is 0.
  explicit SingleWriterGate(uint64_t silence_steps);
  /// True for a sample of `writer` at `step` (the caller's current step) to use.
  bool Offer(const WriterId& writer, uint64_t step);
  std::optional<WriterId> writer() const { return writer_; }

 private:
  uint64_t silence_steps_;
  std::optional<WriterId> writer_;
  uint64_t heard_at_ = 0;
};

class RejectionCounter;

/// The common gate of every service for `state`: CheckState, then the sequence gate with the state's sim_time_s
/// (a repeated or older seq is a replay or a late duplicate; a huge jump or a time that goes back is refused).
/// Returns true for a state to use; otherwise counts the rejection under "state". Never throws.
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
