#include "safety_verifier_node.h"

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"

namespace skyshield::safety_verifier {

SafetyVerifierNode::SafetyVerifierNode(const dds::Participant::Options& participant, SafetyVerifierConfig config)
    : node_(participant, "safety_verifier", config.drone_id),
      core_(std::move(config)),
      command_writer_(node_.participant(), dds::kCommandTopic),
      world_reader_(node_, dds::kWorldTopic, [this](const loop::WorldSample& s) { core_.OnWorld(s); }),
      goal_reader_(node_, dds::kGoalTopic,
                   [this](const loop::GoalSample& s, const dds::WriterGuid& writer) { core_.OnGoal(s, writer); }),
      proposal_reader_(node_, dds::kProposalTopic, [this](const loop::ProposalSample& s) { core_.OnProposal(s); }),
      bounds_reader_(node_, dds::kBoundsTopic, [this](const loop::BoundsSample& s) { core_.OnBounds(s); }),
      state_reader_(node_, dds::kStateTopic, [this](const loop::StateSample& s) { core_.OnState(s, Clock::now()); }) {
  node_.WakeAtDeadline([this] { return core_.NextDeadline(); }, [this] { TryDecide(); });
  node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
  node_.AnnounceReadinessWhenMatched({dds::Matched(command_writer_), dds::Matched(state_reader_), dds::Matched(goal_reader_),
                                      dds::Matched(proposal_reader_), dds::Matched(bounds_reader_), dds::Matched(world_reader_)},
                                     [this] { return core_.has_world() && core_.has_goal(); });
}

int SafetyVerifierNode::Run() {
  spdlog::info("safety verifier running on domain {}", node_.participant().domain_id());
  node_.Run();
  const auto& c = core_.counters();
  spdlog::info("safety verifier stopped: {} commands, {} safe, {} replaced ({} with the backup unproven too), {} rejected "
               "samples, {} decisions with bounds clipped or floored, {} goals refused, {} lockstep waits expired",
               c.commands, c.safe, c.replaced, c.backup_unproven, core_.rejections().total(), c.bounds_clipped, c.goals_refused,
               c.timeouts);
  return 0;
}

void SafetyVerifierNode::TryDecide() {
  if (auto command = core_.Poll(Clock::now())) {
    command->stamp_ns = dds::NowNs();
    if (!command_writer_.Write(dds::Encode(*command))) spdlog::warn("command {} could not be written", command->state_seq);
  }
}

loop::HealthReport SafetyVerifierNode::HealthReport() const {
  loop::HealthReport report;
  const auto& c = core_.counters();
  const uint64_t malformed = state_reader_.malformed() + goal_reader_.malformed() + proposal_reader_.malformed() +
                             bounds_reader_.malformed() + world_reader_.malformed();
  report.status = core_.has_world() ? loop::HealthStatus::kOk : loop::HealthStatus::kDegraded;
  report.processed = c.commands;
  report.rejected_samples = core_.rejections().total() + malformed + state_reader_.refused() + proposal_reader_.refused() +
                            bounds_reader_.refused() + world_reader_.refused();
  report.timeouts = c.timeouts;
  report.latency_us_p50 = core_.verify_time_us().Percentile(50);
  report.latency_us_p99 = core_.verify_time_us().Percentile(99);
  report.detail = "safe=" + std::to_string(c.safe) + " replaced=" + std::to_string(c.replaced) +
                  " no_proposal=" + std::to_string(c.missing_proposals) + " worst_case=" + std::to_string(c.worst_case_fallbacks) +
                  " bounds_clipped=" + std::to_string(c.bounds_clipped) + " backup_unproven=" + std::to_string(c.backup_unproven) +
                  " goals_refused=" + std::to_string(c.goals_refused) + " foreign_states=" + std::to_string(state_reader_.refused()) +
                  " foreign_proposals=" + std::to_string(proposal_reader_.refused()) + " foreign_bounds=" + std::to_string(bounds_reader_.refused()) +
                  " foreign_worlds=" + std::to_string(world_reader_.refused()) + " malformed=" + std::to_string(malformed) + (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  return report;
}

}  // namespace skyshield::safety_verifier
