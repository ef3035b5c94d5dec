#include "loop/loop_sample.h"

namespace skyshield::loop {
namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

const char* TopicOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const StateSample&) { return "state"; },
                               [](const GoalSample&) { return "goal"; },
                               [](const ProposalSample&) { return "action_proposal"; },
                               [](const BoundsSample&) { return "disturbance_bounds"; },
                               [](const CommandSample&) { return "command"; },
                               [](const WorldSample&) { return "world"; },
                               [](const TruthSample&) { return "truth"; },
                               [](const HealthSample&) { return "health"; },
                               [](const MocapPoseSample&) { return "mocap_pose"; }},
                    sample);
}

const std::string& DroneOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const HealthSample& h) -> const std::string& { return h.report.drone_id; },
                               [](const auto& s) -> const std::string& { return s.drone_id; }},
                    sample);
}

int64_t StampOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const WorldSample&) -> int64_t { return 0; },
                               [](const HealthSample& h) -> int64_t { return h.stamp_ns; },
                               [](const auto& s) -> int64_t { return s.stamp_ns; }},
                    sample);
}

}  // namespace skyshield::loop
