#include "recording_samples.h"

namespace skyshield::cli {
namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

const char* TopicOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const loop::StateSample&) { return "state"; },
                               [](const loop::GoalSample&) { return "goal"; },
                               [](const loop::ProposalSample&) { return "action_proposal"; },
                               [](const loop::BoundsSample&) { return "disturbance_bounds"; },
                               [](const loop::CommandSample&) { return "command"; },
                               [](const loop::WorldSample&) { return "world"; },
                               [](const loop::TruthSample&) { return "truth"; },
                               [](const HealthSample&) { return "health"; }},
                    sample);
}

const std::string& DroneOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const HealthSample& h) -> const std::string& { return h.report.drone_id; },
                               [](const auto& s) -> const std::string& { return s.drone_id; }},
                    sample);
}

int64_t StampOf(const LoopSample& sample) {
  return std::visit(Overloaded{[](const loop::WorldSample&) -> int64_t { return 0; },
                               [](const HealthSample& h) -> int64_t { return h.stamp_ns; },
                               [](const auto& s) -> int64_t { return s.stamp_ns; }},
                    sample);
}

}  // namespace skyshield::cli
