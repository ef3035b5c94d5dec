#include "recording_stop_rule.h"

#include <algorithm>
#include <stdexcept>

namespace skyshield::cli {

RecordingStopRule::RecordingStopRule(Options options, Clock::time_point start) : options_(std::move(options)), start_(start) {
  if (options_.duration && options_.duration->count() <= 0) {
    throw std::invalid_argument("RecordingStopRule: duration must be positive, got " +
                                std::to_string(std::chrono::duration<double>(*options_.duration).count()) + " s");
  }
  if (options_.complete_grace.count() < 0) {
    throw std::invalid_argument("RecordingStopRule: complete_grace must be >= 0, got " +
                                std::to_string(std::chrono::duration<double>(options_.complete_grace).count()) + " s");
  }
  if (options_.finished_grace.count() < 0) {
    throw std::invalid_argument("RecordingStopRule: finished_grace must be >= 0, got " +
                                std::to_string(std::chrono::duration<double>(options_.finished_grace).count()) + " s");
  }
}

void RecordingStopRule::OnGoal(const loop::GoalSample& goal, Clock::time_point now) {
  if (goal.drone_id != options_.drone_id || !goal.plan_complete || plan_complete_at_) return;
  plan_complete_at_ = now;
}

void RecordingStopRule::OnHealth(const loop::HealthReport& health, Clock::time_point now) {
  if (health.drone_id != options_.drone_id || health.service != "drone_gateway" || gateway_finished_at_) return;
  if (health.status == loop::HealthStatus::kStopping || health.detail.find("finished=") != std::string::npos) {
    gateway_finished_at_ = now;
  }
}

std::optional<std::string> RecordingStopRule::StopReason(Clock::time_point now) const {
  if (options_.until_complete) {
    if (gateway_finished_at_ && now - *gateway_finished_at_ >= options_.finished_grace) return std::string("gateway_finished");
    if (plan_complete_at_ && now - *plan_complete_at_ >= options_.complete_grace) return std::string("plan_complete");
  }
  if (options_.duration && now - start_ >= *options_.duration) return std::string("duration");
  return std::nullopt;
}

RecordingStopRule::Clock::time_point RecordingStopRule::NextDeadline() const {
  Clock::time_point next = Clock::time_point::max();
  if (options_.until_complete && plan_complete_at_) next = std::min(next, *plan_complete_at_ + options_.complete_grace);
  if (options_.until_complete && gateway_finished_at_) next = std::min(next, *gateway_finished_at_ + options_.finished_grace);
  if (options_.duration) next = std::min(next, start_ + *options_.duration);
  return next;
}

}  // namespace skyshield::cli
