#include "synthetic_run.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "config/scenario_loader.h"
#include "safety_verifier/recording_replay.h"
#include "safety_verifier/safety_verifier_core.h"

namespace skyshield::synthetic {
namespace {

using safety_verifier::Clock;
constexpr int64_t kMs = 1000000;
constexpr int64_t kEpochNs = 1700000000000000000;

Clock::time_point At(int64_t t_ns) { return Clock::time_point(std::chrono::nanoseconds(t_ns)); }

}  // namespace

SyntheticRun MakeSyntheticRunImpl(const std::string& source_dir, uint64_t steps, uint32_t seed, bool real_time,
                                  const BoundsRewrite& rewrite);

SyntheticRun MakeSyntheticRun(const std::string& source_dir, uint64_t steps, uint32_t seed, bool real_time) {
  return MakeSyntheticRunImpl(source_dir, steps, seed, real_time, nullptr);
}

SyntheticRun MakeSyntheticRunWithBounds(const std::string& source_dir, uint64_t steps, uint32_t seed, const BoundsRewrite& rewrite) {
  return MakeSyntheticRunImpl(source_dir, steps, seed, false, rewrite);
}

SyntheticRun MakeSyntheticRunImpl(const std::string& source_dir, uint64_t steps, uint32_t seed, bool real_time,
                                  const BoundsRewrite& rewrite) {
  SyntheticRun run;
  const std::string path = source_dir + "/deploy/scenarios/canyon.textproto";
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  run.scenario_text = text.str();
  run.scenario = config::ParseScenario(run.scenario_text, path);
  run.steps = steps;
  const safety_verifier::SafetyVerifierConfig config = safety_verifier::BuildSafetyVerifierConfig(
      run.scenario, "cf1", safety_verifier::SafetyVerifierConfig{}.lockstep_wait, 5,
      real_time ? safety_verifier::TimingMode::kRealTime : safety_verifier::TimingMode::kLockstep);
  safety_verifier::SafetyVerifierCore core(config);
  const int64_t wait_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(real_time ? config.realtime_decision_delay : config.lockstep_wait).count();
  const int64_t period_ns = static_cast<int64_t>(config.dt_s * 1e9);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> jitter(0, 400000);

  // Events the verifier receives, by time (ns since the start of the run).
  std::multimap<int64_t, loop::LoopSample> events;
  const auto record = [&](const loop::LoopSample& sample, int64_t t_ns) {
    run.recorded.push_back(loop::TimedSample{sample, kEpochNs + t_ns + jitter(rng)});
  };

  loop::WorldSample world;
  world.drone_id = "cf1";
  world.scenario_name = run.scenario.name;
  world.footprint_half_extents_m = run.scenario.shield.footprint_half_extents_m;
  for (const auto& prism : run.scenario.shield.obstacles) {
    world.obstacles.push_back(loop::PrismSample{prism.vertices(), prism.z_min_m(), prism.z_max_m()});
  }
  events.emplace(1 * kMs, world);

  const double hover = run.scenario.quadrotor.HoverThrustN();
  const auto schedule_step = [&](uint64_t k, int64_t t_state) {
    loop::StateSample state;
    state.drone_id = "cf1";
    state.seq = k;
    state.stamp_ns = kEpochNs + t_state - 100000;
    state.sim_time_s = static_cast<double>(k) * config.dt_s;
    const double y = 0.9 + 0.012 * static_cast<double>(k);
    // Steps 44–52: off-centre in the narrow part, where a hard pitch reaches a wall.
    const double x = k >= 44 && k <= 52 ? (k % 8 < 4 ? 0.06 : -0.06) : 0.01 * std::sin(0.3 * static_cast<double>(k));
    state.x << x, y, 0.5, 0.01 * std::cos(0.2 * static_cast<double>(k)), 0.02, 0.0;
    state.applied << hover, 0.0, 0.0;
    state.applied_source = k == 0 ? loop::CommandSource::kNone : loop::CommandSource::kPolicy;
    events.emplace(t_state, state);

    loop::GoalSample goal;
    goal.drone_id = "cf1";
    goal.seq = k;
    goal.stamp_ns = kEpochNs + t_state;
    goal.goal << 0.0, 1.0 + 0.05 * static_cast<double>(k / 10), 0.5, 0.0, 0.0, 0.0;
    goal.plan_index = static_cast<uint32_t>(k / 10);
    events.emplace(t_state + 1 * kMs, goal);

    // The policy: cautious on even steps, a hard roll or pitch on odd ones; missing on steps 20–22 (it is
    // then presumed dead), after the bounds on step 23, and late (past the verifier's wait) on step 12.
    loop::ProposalSample proposal;
    proposal.drone_id = "cf1";
    proposal.state_seq = k;
    proposal.stamp_ns = kEpochNs + t_state + kMs;
    proposal.policy_version = k;
    if (k % 2 == 0) {
      proposal.u << hover, 0.0, -0.005;
    } else {
      proposal.u << hover * 1.1, (k % 4 == 1 ? 0.3 : -0.3), 0.25;
    }
    if (k == 12) {
      events.emplace(t_state + wait_ns + 150 * kMs, proposal);
    } else if (k == 23) {
      events.emplace(t_state + 4 * kMs, proposal);
    } else if (k < 20 || k > 22) {
      events.emplace(t_state + 2 * kMs, proposal);
    }

    // The predictor: warm-up first, then learned; missing on steps 5–6 (stale bounds of step 4 are used) and
    // 30–37 (too stale: the worst case).
    loop::BoundsSample bounds;
    bounds.drone_id = "cf1";
    bounds.state_seq = k;
    bounds.stamp_ns = kEpochNs + t_state + 2 * kMs;
    const double scale = k < 3 ? 1.0 : 0.3 + 0.02 * static_cast<double>(k % 7);
    bounds.lower = run.scenario.worst_case_envelope.lower * scale;
    bounds.upper = run.scenario.worst_case_envelope.upper * scale;
    bounds.kind = k < 3 ? loop::BoundsKind::kWarmup : loop::BoundsKind::kLearned;
    bool send = !(k == 5 || k == 6 || (k >= 30 && k <= 37));
    if (rewrite) rewrite(k, run.scenario, bounds, send);
    if (send) events.emplace(t_state + 3 * kMs, bounds);

    loop::TruthSample truth;
    truth.drone_id = "cf1";
    truth.state_seq = k;
    truth.stamp_ns = state.stamp_ns;
    record(truth, t_state);  // not the verifier's; the replay ignores it
  };

  if (real_time) {
    for (uint64_t k = 0; k < steps; ++k) schedule_step(k, 10 * kMs + static_cast<int64_t>(k) * period_ns);
  } else {
    schedule_step(0, 10 * kMs);
  }
  uint64_t decided = 0;
  while (decided < steps && (!events.empty() || core.NextDeadline() != Clock::time_point::max())) {
    const int64_t next_event = events.empty() ? std::numeric_limits<int64_t>::max() : events.begin()->first;
    const Clock::time_point deadline = core.NextDeadline();
    int64_t now = next_event;
    if (deadline != Clock::time_point::max() && (events.empty() || deadline < At(next_event))) {
      now = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
    } else {
      const loop::LoopSample sample = events.begin()->second;
      events.erase(events.begin());
      record(sample, now);
      if (const auto* s = std::get_if<loop::StateSample>(&sample)) {
        core.OnState(*s, At(now));
      } else if (const auto* g = std::get_if<loop::GoalSample>(&sample)) {
        core.OnGoal(*g);
      } else if (const auto* p = std::get_if<loop::ProposalSample>(&sample)) {
        core.OnProposal(*p);
      } else if (const auto* b = std::get_if<loop::BoundsSample>(&sample)) {
        core.OnBounds(*b);
      } else if (const auto* w = std::get_if<loop::WorldSample>(&sample)) {
        core.OnWorld(*w);
      }
    }
    if (auto command = core.Poll(At(now))) {
      command->stamp_ns = kEpochNs + now;
      record(*command, now + 300000);
      ++decided;
      if (command->safe) {
        ++run.safe_commands;
      } else {
        ++run.replaced_commands;
      }
      if (!command->proposal_received) ++run.no_proposal_commands;
      ++run.reasons[command->reason.substr(0, command->reason.find('+'))];  // "obstacle+backup_unproven" is an obstacle
      if (!real_time && decided < steps) schedule_step(command->state_seq + 1, now + 1 * kMs);
    }
  }
  std::stable_sort(run.recorded.begin(), run.recorded.end(),
                   [](const loop::TimedSample& a, const loop::TimedSample& b) { return a.receive_time_ns < b.receive_time_ns; });
  return run;
}

}  // namespace skyshield::synthetic
