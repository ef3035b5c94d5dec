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
///   (reason "plan_complete": the last states, commands and health of the landing get recorded too), or
///   `finished_grace` after the drone's gateway reports its flight finished (reason "gateway_finished"): its
///   health detail carries "finished=<reason>" or its status is STOPPING, the last thing it publishes. The
///   grace matters: the last state and command travel on other writers than that health report, so they can
///   arrive after it (without it, about one full-canyon recording in ten missed its last step).
class RecordingStopRule {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::string drone_id = "cf1";
    bool until_complete = false;
    std::optional<Clock::duration> duration;
    Clock::duration complete_grace = std::chrono::seconds(1);
    Clock::duration finished_grace = std::chrono::milliseconds(300);
  };

  /// @throws std::invalid_argument if duration is not positive or complete_grace or finished_grace is negative.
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
  std::optional<Clock::time_point> gateway_finished_at_;
};

}  // namespace skyshield::cli
