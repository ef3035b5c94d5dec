#include "top_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "loop/loop_validation.h"

namespace skyshield::cli {
namespace {

/// counts[key]++, or counts["other"]++ once the map holds TopModel::kMaxKinds keys.
void CountKind(std::map<std::string, uint64_t>& counts, const std::string& key) {
  const auto it = counts.find(key);
  if (it != counts.end()) {
    ++it->second;
  } else {
    ++counts[counts.size() < TopModel::kMaxKinds ? key : "other"];
  }
}

void Count(TopCommandStats& stats, const loop::CommandSample& command) {
  ++stats.commands;
  if (command.safe) {
    ++stats.safe;
  } else {
    ++stats.replaced;
  }
  CountKind(stats.by_source, loop::ToString(command.source));
  CountKind(stats.by_reason, command.reason);
}

void Count(TopBoundsStats& stats, const loop::BoundsSample& bounds) {
  ++stats.bounds;
  CountKind(stats.by_kind, loop::ToString(bounds.kind));
}

/// a − b in ns as a double: exact when it fits int64 (the usual case), else from the doubles (a hostile stamp
/// such as INT64_MIN must not overflow the subtraction).
double DifferenceNs(int64_t a, int64_t b) {
  int64_t difference = 0;
  if (!__builtin_sub_overflow(a, b, &difference)) return static_cast<double>(difference);
  return static_cast<double>(a) - static_cast<double>(b);
}

/// loop::Check* for the drone the sample names.
bool Valid(const loop::LoopSample& sample) {
  const std::string& drone = loop::DroneOf(sample);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const dynamics::Input any_lower = dynamics::Input::Constant(-kInf), any_upper = dynamics::Input::Constant(kInf);
  return std::visit(
      [&](const auto& s) -> bool {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, loop::StateSample>) return !loop::CheckState(s, drone);
        if constexpr (std::is_same_v<T, loop::GoalSample>) return !loop::CheckGoal(s, drone);
        if constexpr (std::is_same_v<T, loop::ProposalSample>) return !loop::CheckProposal(s, drone);
        if constexpr (std::is_same_v<T, loop::BoundsSample>) return !loop::CheckBounds(s, drone);
        if constexpr (std::is_same_v<T, loop::CommandSample>) return !loop::CheckCommand(s, drone, any_lower, any_upper);
        if constexpr (std::is_same_v<T, loop::WorldSample>) return !loop::CheckWorld(s, drone);
        if constexpr (std::is_same_v<T, loop::TruthSample>) return !loop::CheckTruth(s, drone);
        if constexpr (std::is_same_v<T, loop::MocapPoseSample>) return !loop::CheckMocapPose(s, drone);
        if constexpr (std::is_same_v<T, loop::HealthSample>) {
          const loop::HealthReport& r = s.report;
          return !r.service.empty() && r.service.size() <= 64 && r.drone_id.size() <= 64 && std::isfinite(r.latency_us_p50) &&
                 std::isfinite(r.latency_us_p99);
        }
        return false;
      },
      sample);
}

}  // namespace

const std::vector<std::string>& TopTopics() {
  static const std::vector<std::string> topics = {"state", "goal", "action_proposal", "disturbance_bounds",
                                                  "command", "world", "truth", "health", "mocap_pose"};
  return topics;
}

double TopCommandStats::safe_share() const { return commands == 0 ? 0.0 : static_cast<double>(safe) / static_cast<double>(commands); }
double TopCommandStats::replaced_share() const {
  return commands == 0 ? 0.0 : static_cast<double>(replaced) / static_cast<double>(commands);
}

double TopBoundsStats::share(const std::string& kind) const {
  const auto it = by_kind.find(kind);
  return bounds == 0 || it == by_kind.end() ? 0.0 : static_cast<double>(it->second) / static_cast<double>(bounds);
}

TopModel::TopModel(int64_t start_ns) : interval_start_ns_(start_ns) {}

void TopModel::Add(const loop::LoopSample& sample, int64_t receive_time_ns) {
  if (!Valid(sample)) {
    ++rejected_;
    return;
  }
  const std::string& id = loop::DroneOf(sample);
  auto found = drones_.find(id);
  if (found == drones_.end()) {
    if (drones_.size() >= kMaxDrones) {
      ++dropped_;
      return;
    }
    found = drones_.emplace(id, DroneAccumulator{}).first;
  }
  DroneAccumulator& drone = found->second;
  TopicAccumulator& topic = drone.topics[loop::TopicOf(sample)];
  ++topic.interval;
  ++topic.total;
  if (!std::holds_alternative<loop::WorldSample>(sample)) {
    topic.latency_ms.Add(DifferenceNs(receive_time_ns, loop::StampOf(sample)) * 1e-6);
  }
  if (const auto* state = std::get_if<loop::StateSample>(&sample)) {
    drone.last_state_seq = state->seq;
    if (state->applied_source == loop::CommandSource::kFailsafe) {
      ++drone.failsafe_interval;
      ++drone.failsafe_total;
    }
  } else if (const auto* command = std::get_if<loop::CommandSample>(&sample)) {
    Count(drone.commands_interval, *command);
    Count(drone.commands_total, *command);
  } else if (const auto* bounds = std::get_if<loop::BoundsSample>(&sample)) {
    Count(drone.bounds_interval, *bounds);
    Count(drone.bounds_total, *bounds);
  } else if (const auto* health = std::get_if<loop::HealthSample>(&sample)) {
    if (drone.health.size() >= kMaxServices && drone.health.count(health->report.service) == 0) {
      ++dropped_;
      return;
    }
    TopServiceHealth& latest = drone.health[health->report.service];
    latest.report = health->report;
    latest.stamp_ns = health->stamp_ns;
    latest.receive_time_ns = receive_time_ns;
  }
}

TopSnapshot TopModel::TakeSnapshot(int64_t now_ns) {
  if (now_ns <= interval_start_ns_) {
    throw std::invalid_argument("TopModel::TakeSnapshot: time " + std::to_string(now_ns) + " ns is not after the interval start " +
                                std::to_string(interval_start_ns_) + " ns");
  }
  TopSnapshot snapshot;
  snapshot.time_ns = now_ns;
  snapshot.interval_s = static_cast<double>(now_ns - interval_start_ns_) * 1e-9;
  snapshot.rejected_samples = rejected_;
  snapshot.dropped_drones_samples = dropped_;
  for (auto& [id, drone] : drones_) {
    TopDroneView view;
    view.drone_id = id;
    for (const std::string& name : TopTopics()) {
      TopTopicStats stats;
      stats.topic = name;
      const auto it = drone.topics.find(name);
      if (it != drone.topics.end()) {
        TopicAccumulator& acc = it->second;
        stats.interval_samples = acc.interval;
        stats.total_samples = acc.total;
        stats.rate_hz = static_cast<double>(acc.interval) / snapshot.interval_s;
        if (acc.latency_ms.count() > 0) {
          stats.latency_ms_p50 = acc.latency_ms.Percentile(50.0);
          stats.latency_ms_p99 = acc.latency_ms.Percentile(99.0);
        }
        acc.interval = 0;
        acc.latency_ms = util::LatencyStats(kLatencyCapacity);
      }
      view.topics.push_back(std::move(stats));
    }
    view.commands_interval = drone.commands_interval;
    view.commands_total = drone.commands_total;
    view.bounds_interval = drone.bounds_interval;
    view.bounds_total = drone.bounds_total;
    view.failsafe_steps_interval = drone.failsafe_interval;
    view.failsafe_steps_total = drone.failsafe_total;
    view.last_state_seq = drone.last_state_seq;
    for (auto& [service, health] : drone.health) {
      TopServiceHealth h = health;
      h.age_s = DifferenceNs(now_ns, health.receive_time_ns) * 1e-9;
      view.health.push_back(std::move(h));
    }
    drone.commands_interval = {};
    drone.bounds_interval = {};
    drone.failsafe_interval = 0;
    snapshot.drones.push_back(std::move(view));
  }
  interval_start_ns_ = now_ns;
  return snapshot;
}

}  // namespace skyshield::cli
