#include "metrics/flight_trace.h"

#include <iterator>
#include <map>
#include <stdexcept>

namespace skyshield::metrics {

FlightTrace BuildFlightTrace(const std::vector<loop::TimedSample>& samples, const dynamics::PredictionModel& model,
                             const dynamics::Input& u_hover) {
  FlightTrace trace;
  for (const loop::TimedSample& timed : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) {
      trace.drone_id = s->drone_id;
      break;
    }
  }
  std::map<uint64_t, FlightStep> steps;
  std::map<uint64_t, loop::GoalSample> goals;
  std::map<uint64_t, dynamics::Input> applied_into;  // state k carries the input applied from k−1 to k
  const auto step_at = [&steps](uint64_t seq) -> FlightStep& {
    FlightStep& step = steps[seq];
    step.seq = seq;
    return step;
  };
  for (const loop::TimedSample& timed : samples) {
    if (loop::DroneOf(timed.sample) != trace.drone_id) continue;
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) {
      if (applied_into.count(s->seq)) continue;  // a repeated state: keep the first
      FlightStep& step = step_at(s->seq);
      step.sim_time_s = s->sim_time_s;
      step.x = s->x;
      step.attitude_rad = s->attitude_rad;
      step.position_std_m = s->position_std_m;
      step.applied_source = s->applied_source;
      applied_into[s->seq] = s->applied;
    } else if (const auto* c = std::get_if<loop::CommandSample>(&timed.sample)) {
      if (!step_at(c->state_seq).command) step_at(c->state_seq).command = *c;
    } else if (const auto* b = std::get_if<loop::BoundsSample>(&timed.sample)) {
      if (!step_at(b->state_seq).bounds) step_at(b->state_seq).bounds = *b;
    } else if (const auto* p = std::get_if<loop::ProposalSample>(&timed.sample)) {
      if (!step_at(p->state_seq).proposal) step_at(p->state_seq).proposal = *p;
    } else if (const auto* t = std::get_if<loop::TruthSample>(&timed.sample)) {
      if (!step_at(t->state_seq).truth) step_at(t->state_seq).truth = *t;
    } else if (const auto* g = std::get_if<loop::GoalSample>(&timed.sample)) {
      goals.emplace(g->seq, *g);
    } else if (const auto* w = std::get_if<loop::WorldSample>(&timed.sample)) {
      if (!trace.world) trace.world = *w;
    }
  }
  // Samples about steps without a state (the state was lost) are dropped: a step is a measured state.
  for (auto it = steps.begin(); it != steps.end();) it = applied_into.count(it->first) ? std::next(it) : steps.erase(it);
  for (auto& [seq, step] : steps) {
    if (const auto g = goals.upper_bound(seq); g != goals.begin()) step.goal = std::prev(g)->second;
    const auto next = steps.find(seq + 1);
    if (next != steps.end()) {
      const Eigen::Vector3d delta_u = applied_into.at(seq + 1) - u_hover;
      try {
        const Eigen::VectorXd w = model.Disturbance(model.StateOf(step.x, step.attitude_rad), delta_u,
                                                    model.StateOf(next->second.x, next->second.attitude_rad));
        step.w = w.head<dynamics::kStateSize>();
        if (w.size() > dynamics::kStateSize) step.attitude_w = w.tail<2>();
      } catch (const std::invalid_argument&) {
        // A non-finite state or input in the recording: no disturbance for this step.
      }
    }
  }
  trace.steps.reserve(steps.size());
  for (auto& [seq, step] : steps) trace.steps.push_back(std::move(step));
  return trace;
}

}  // namespace skyshield::metrics
