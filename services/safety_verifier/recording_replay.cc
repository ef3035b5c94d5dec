#include "recording_replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace skyshield::safety_verifier {
namespace {

// An input of the verifier other than the state, in receive order.
struct Input {
  size_t index = 0;            // position in the recording
  int64_t receive_time_ns = 0;
  uint64_t key = 0;            // the step it belongs to (goal.seq, state_seq; 0 for the world)
  bool keyed = true;           // false: the world, which belongs to no step
  const loop::LoopSample* sample = nullptr;
};

void Feed(SafetyVerifierCore& core, const loop::LoopSample& sample) {
  if (const auto* goal = std::get_if<loop::GoalSample>(&sample)) {
    core.OnGoal(*goal);
  } else if (const auto* proposal = std::get_if<loop::ProposalSample>(&sample)) {
    core.OnProposal(*proposal);
  } else if (const auto* bounds = std::get_if<loop::BoundsSample>(&sample)) {
    core.OnBounds(*bounds);
  } else if (const auto* world = std::get_if<loop::WorldSample>(&sample)) {
    core.OnWorld(*world);
  }
}

std::vector<std::string> DifferingFields(const loop::CommandSample& recorded, const loop::CommandSample& replayed, double tolerance) {
  std::vector<std::string> fields;
  if (recorded.safe != replayed.safe) fields.emplace_back("safe");
  if (recorded.source != replayed.source) fields.emplace_back("source");
  if (recorded.reason != replayed.reason) fields.emplace_back("reason");
  static const char* kValueNames[3] = {"thrust_n", "roll_rad", "pitch_rad"};
  for (int i = 0; i < 3; ++i) {
    // Written so that a NaN on either side differs.
    if (!(std::abs(recorded.u(i) - replayed.u(i)) <= tolerance)) fields.emplace_back(kValueNames[i]);
  }
  if (recorded.verdict_step != replayed.verdict_step) fields.emplace_back("verdict_step");
  if (recorded.bounds_kind != replayed.bounds_kind) fields.emplace_back("bounds_kind");
  if (recorded.proposal_received != replayed.proposal_received) fields.emplace_back("proposal_received");
  return fields;
}

}  // namespace

ReplayResult ReplaySafetyVerifier(const SafetyVerifierConfig& config, const std::vector<loop::TimedSample>& samples,
                                  const ReplayOptions& options) {
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance)) {
    throw std::invalid_argument("ReplaySafetyVerifier: tolerance must be finite and >= 0, got " + std::to_string(options.tolerance));
  }
  SafetyVerifierCore core(config);
  const std::string& drone = config.drone_id;
  // How long after state(k) the verifier still takes inputs into account for step k.
  const int64_t wait_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              config.mode == TimingMode::kLockstep ? config.lockstep_wait
                                                                                     : config.realtime_decision_delay)
                              .count();

  // The drone's states and commands by step (first occurrence), its other inputs in receive order.
  std::map<uint64_t, const loop::TimedSample*> states;
  std::map<uint64_t, const loop::CommandSample*> commands;
  std::vector<Input> inputs;
  for (size_t i = 0; i < samples.size(); ++i) {
    const loop::TimedSample& timed = samples[i];
    if (loop::DroneOf(timed.sample) != drone) continue;
    Input input{i, timed.receive_time_ns, 0, true, &timed.sample};
    if (const auto* state = std::get_if<loop::StateSample>(&timed.sample)) {
      states.emplace(state->seq, &timed);
    } else if (const auto* command = std::get_if<loop::CommandSample>(&timed.sample)) {
      commands.emplace(command->state_seq, command);
    } else if (const auto* goal = std::get_if<loop::GoalSample>(&timed.sample)) {
      input.key = goal->seq;
      inputs.push_back(input);
    } else if (const auto* proposal = std::get_if<loop::ProposalSample>(&timed.sample)) {
      input.key = proposal->state_seq;
      inputs.push_back(input);
    } else if (const auto* bounds = std::get_if<loop::BoundsSample>(&timed.sample)) {
      input.key = bounds->state_seq;
      inputs.push_back(input);
    } else if (std::holds_alternative<loop::WorldSample>(timed.sample)) {
      input.keyed = false;
      inputs.push_back(input);
    }
  }
  std::stable_sort(inputs.begin(), inputs.end(), [](const Input& a, const Input& b) { return a.receive_time_ns < b.receive_time_ns; });

  ReplayResult result;
  result.steps = states.size();
  for (const auto& [seq, command] : commands) {
    if (states.count(seq) == 0) ++result.commands_without_state;
  }

  // The inputs are consumed in receive order by a cursor; one whose step is still ahead waits in `ahead`.
  size_t cursor = 0;
  std::multimap<uint64_t, Input*> ahead;
  uint64_t step_index = 0;
  for (const auto& [k, timed_state] : states) {
    const auto& state = std::get<loop::StateSample>(timed_state->sample);
    const int64_t t_state = timed_state->receive_time_ns;
    // A receive time near INT64_MAX (a damaged or crafted recording) saturates instead of overflowing.
    const int64_t cutoff = t_state > std::numeric_limits<int64_t>::max() - wait_ns ? std::numeric_limits<int64_t>::max()
                                                                                   : t_state + wait_ns;
    // Each step on its own stretch of the core's clock, longer than any wait (a minute at most) plus its
    // deadlines: those of one step never reach the next. Two minutes a step lasts 4·10⁷ steps (a year at
    // 50 Hz) before the clock's int64 ns would overflow; 2 h a step did after 1.3·10⁶ steps (7 h of flight).
    const Clock::time_point now = Clock::time_point(std::chrono::minutes(2) * static_cast<int64_t>(step_index++));
    std::optional<loop::CommandSample> decided;
    bool state_fed = false;
    // Feeds every input received up to `until` (inclusive or not) whose step has come, polling after each once
    // the state is in, as the node does.
    const auto feed_until = [&, k = k](int64_t until, bool inclusive) {
      const auto received = [&](const Input& in) { return inclusive ? in.receive_time_ns <= until : in.receive_time_ns < until; };
      const auto feed = [&](Input& in) {
        Feed(core, *in.sample);
        if (in.keyed && in.key < k && states.count(in.key) != 0) ++result.late_inputs;
        if (state_fed && !decided) decided = core.Poll(now);
      };
      // Those passed by the cursor while their step was still ahead, and those the cursor reaches now, merged
      // in receive order.
      std::vector<Input*> batch;
      for (auto it = ahead.begin(); it != ahead.end() && it->first <= k;) {
        if (received(*it->second)) {
          batch.push_back(it->second);
          it = ahead.erase(it);
        } else {
          ++it;
        }
      }
      for (; cursor < inputs.size() && received(inputs[cursor]); ++cursor) {
        Input& in = inputs[cursor];
        if (in.keyed && in.key > k) {
          ahead.emplace(in.key, &in);
        } else {
          batch.push_back(&in);
        }
      }
      std::sort(batch.begin(), batch.end(), [](const Input* a, const Input* b) {
        return a->receive_time_ns != b->receive_time_ns ? a->receive_time_ns < b->receive_time_ns : a->index < b->index;
      });
      for (Input* in : batch) feed(*in);
    };

    // 1. Inputs that were there before state(k).
    feed_until(t_state, false);
    // 2. state(k), then what arrived within the verifier's wait.
    core.OnState(state, now);
    state_fed = true;
    decided = core.Poll(now);
    feed_until(cutoff, true);
    // 3. The wait expired: decide with what is there.
    if (!decided) decided = core.Poll(now + std::chrono::hours(1));

    const auto recorded = commands.find(k);
    if (recorded == commands.end()) {
      ++result.missing_commands;
      continue;
    }
    ++result.compared;
    std::vector<std::string> fields =
        decided ? DifferingFields(*recorded->second, *decided, options.tolerance) : std::vector<std::string>{"decision"};
    if (fields.empty()) {
      ++result.agree;
      continue;
    }
    ++result.disagree;
    if (result.disagreeing_steps.size() < options.max_listed_disagreements) result.disagreeing_steps.push_back(k);
    if (!result.first_disagreement) result.first_disagreement = CommandMismatch{k, std::move(fields), *recorded->second, decided};
  }
  result.rejected_samples = core.rejections().total();
  return result;
}

nlohmann::json CommandToJson(const loop::CommandSample& c) {
  return nlohmann::json{{"state_seq", c.state_seq},
                        {"safe", c.safe},
                        {"source", loop::ToString(c.source)},
                        {"reason", c.reason},
                        {"thrust_n", c.u(0)},
                        {"roll_rad", c.u(1)},
                        {"pitch_rad", c.u(2)},
                        {"verdict_step", c.verdict_step},
                        {"bounds_kind", loop::ToString(c.bounds_kind)},
                        {"proposal_received", c.proposal_received}};
}

nlohmann::json ReplayResultToJson(const ReplayResult& r) {
  nlohmann::json j{{"steps", r.steps},
                   {"compared", r.compared},
                   {"agree", r.agree},
                   {"disagree", r.disagree},
                   {"missing_commands", r.missing_commands},
                   {"commands_without_state", r.commands_without_state},
                   {"late_inputs", r.late_inputs},
                   {"rejected_samples", r.rejected_samples},
                   {"first_disagreement", nullptr},
                   {"disagreeing_steps", r.disagreeing_steps}};
  if (r.first_disagreement) {
    const CommandMismatch& m = *r.first_disagreement;
    j["first_disagreement"] = nlohmann::json{{"step", m.step},
                                             {"fields", m.fields},
                                             {"recorded", CommandToJson(m.recorded)},
                                             {"replayed", m.replayed ? CommandToJson(*m.replayed) : nlohmann::json(nullptr)}};
  }
  return j;
}

}  // namespace skyshield::safety_verifier
