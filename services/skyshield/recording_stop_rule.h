#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "loop/loop_messages.h"

namespace skyshield::cli {

/// When `skyshield record` stops by itself (a signal stops it at any time). DDS-free, time passed in.
///
/// - after `duration` (if set): reason "duration";
/// - with `until_complete`: `complete_grace` after the first goal of the drone with plan_complete arrived
///   (reason "plan_complete": the last states, commands and health of the landing get recorded too), or as
///   soon as the drone's gateway reports its flight finished (reason "gateway_finished"): its health
///   detail carries "finished=<reason>" or its status is STOPPING, the last thing it publishes.
class RecordingStopRule {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::string drone_id = "cf1";
    bool until_complete = false;
    std::optional<Clock::duration> duration;
    Clock::duration complete_grace = std::chrono::seconds(1);
  };

  /// @throws std::invalid_argument if duration is not positive or complete_grace is negative.
  RecordingStopRule(Options options, Clock::time_point start);

  void OnGoal(const loop::GoalSample& goal, Clock::time_point now);
  void OnHealth(const loop::HealthReport& health, Clock::time_point now);

  /// The reason to stop at `now`, or std::nullopt to go on.
  std::optional<std::string> StopReason(Clock::time_point now) const;
  /// The next time StopReason may change by time alone (time_point::max() if none).
  Clock::time_point NextDeadline() const;

 private:
  Options options_;
  Clock::time_point start_;
  std::optional<Clock::time_point> plan_complete_at_;
  bool gateway_finished_ = false;
};

}  // namespace skyshield::cli
