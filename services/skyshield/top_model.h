#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "loop/loop_messages.h"
#include "loop/loop_sample.h"
#include "util/latency_stats.h"

// `skyshield top`: what the bus carries per drone, aggregated over fixed intervals (like `ros2 topic hz`).
// DDS-free: samples come in with their receive time, snapshots go out to top_view.h for rendering.

namespace skyshield::cli {

/// The topics in the order top shows them (DESIGN §2).
const std::vector<std::string>& TopTopics();

struct TopTopicStats {
  std::string topic;
  uint64_t interval_samples = 0;
  uint64_t total_samples = 0;
  /// interval_samples / interval length, Hz.
  double rate_hz = 0.0;
  /// Latency = receive time − the publisher's stamp_ns over the interval's samples (nearest-rank
  /// percentiles of its most recent 65536), ms; absent for topics without a stamp (world) or without samples
  /// in the interval.
  std::optional<double> latency_ms_p50;
  std::optional<double> latency_ms_p99;
};

/// Verdicts of the `command` topic.
struct TopCommandStats {
  uint64_t commands = 0;
  uint64_t safe = 0;      ///< the proposal was judged safe (applied)
  uint64_t replaced = 0;  ///< not safe: the backup (or no proposal) acted
  std::map<std::string, uint64_t> by_source;  ///< loop::ToString(CommandSource) → count
  std::map<std::string, uint64_t> by_reason;  ///< Command.reason → count
  /// safe / commands (0 without commands).
  double safe_share() const;
  double replaced_share() const;
};

/// Kinds of the `disturbance_bounds` topic.
struct TopBoundsStats {
  uint64_t bounds = 0;
  std::map<std::string, uint64_t> by_kind;  ///< loop::ToString(BoundsKind) → count
  /// by_kind[kind] / bounds (0 without bounds).
  double share(const std::string& kind) const;
};

/// The latest health report of one service.
struct TopServiceHealth {
  loop::HealthReport report;
  int64_t stamp_ns = 0;
  int64_t receive_time_ns = 0;
  /// Snapshot time − receive time, s.
  double age_s = 0.0;
};

struct TopDroneView {
  std::string drone_id;
  std::vector<TopTopicStats> topics;  ///< one per TopTopics(), in that order
  TopCommandStats commands_interval, commands_total;
  TopBoundsStats bounds_interval, bounds_total;
  /// States whose applied_source is the gateway's fail-safe (the step before was flown by its LQR hold).
  uint64_t failsafe_steps_interval = 0, failsafe_steps_total = 0;
  std::optional<uint64_t> last_state_seq;
  std::vector<TopServiceHealth> health;  ///< by service name
};

struct TopSnapshot {
  int64_t time_ns = 0;      ///< end of the interval
  double interval_s = 0.0;  ///< its length
  std::vector<TopDroneView> drones;  ///< by drone id
  /// Samples not shown (since start): invalid ones (loop::Check*, for their own drone), and those of drones
  /// beyond TopModel::kMaxDrones.
  uint64_t rejected_samples = 0;
  uint64_t dropped_drones_samples = 0;
};

/// Aggregates samples per drone and topic; TakeSnapshot closes an interval. Single-threaded.
class TopModel {
 public:
  /// @param start_ns beginning of the first interval (CLOCK_REALTIME ns).
  explicit TopModel(int64_t start_ns);

  /// Validates the sample first (loop::Check* for the drone it names; a command's input is not checked
  /// against U, which top does not know): an invalid one is counted, not shown. At most kMaxDrones drones, 16
  /// services per drone and 32 reasons and sources are kept (a further one counts under "other"), so a flood
  /// of made-up ids cannot grow the model without bound.
  void Add(const loop::LoopSample& sample, int64_t receive_time_ns);
  static constexpr size_t kMaxDrones = 16;
  static constexpr size_t kMaxServices = 16;
  static constexpr size_t kMaxKinds = 32;

  /// The statistics of the interval since the previous snapshot (or start) up to `now_ns`, and the totals;
  /// starts the next interval.
  /// @throws std::invalid_argument if now_ns is not after the previous snapshot time.
  TopSnapshot TakeSnapshot(int64_t now_ns);

 private:
  /// Latency percentiles cover at most this many of an interval's samples (its most recent ones).
  static constexpr size_t kLatencyCapacity = 65536;
  struct TopicAccumulator {
    uint64_t interval = 0, total = 0;
    util::LatencyStats latency_ms{kLatencyCapacity};
  };
  struct DroneAccumulator {
    std::map<std::string, TopicAccumulator> topics;
    TopCommandStats commands_interval, commands_total;
    TopBoundsStats bounds_interval, bounds_total;
    uint64_t failsafe_interval = 0, failsafe_total = 0;
    std::optional<uint64_t> last_state_seq;
    std::map<std::string, TopServiceHealth> health;
  };

  int64_t interval_start_ns_;
  std::map<std::string, DroneAccumulator> drones_;
  uint64_t rejected_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace skyshield::cli
