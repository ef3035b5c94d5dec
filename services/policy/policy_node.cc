#include "policy_node.h"

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"
#include "learning/policy_checkpoint.h"

namespace skyshield::policy {

PolicyNode::PolicyNode(const dds::Participant::Options& participant, PolicyConfig config)
    : node_(participant, "policy", config.drone_id),
      core_(std::move(config)),
      proposal_writer_(node_.participant(), dds::kProposalTopic),
      goal_reader_(node_, dds::kGoalTopic, [this](const loop::GoalSample& s) { core_.OnGoal(s); }),
      command_reader_(node_, dds::kCommandTopic,
                      [this](const loop::CommandSample& s) {
                        core_.OnCommand(s);
                        AfterCommand();
                      }),
      state_reader_(node_, dds::kStateTopic, [this](const loop::StateSample& s) { core_.OnState(s, Clock::now()); }) {
  // After every sample (a command may be what state(k) waited for) and at the goal wait's end.
  node_.WakeAtDeadline([this] { return core_.NextDeadline(); }, [this] { TryPropose(); });
  node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
  node_.AnnounceReadinessWhenMatched({dds::Matched(proposal_writer_), dds::Matched(goal_reader_), dds::Matched(command_reader_),
                                      dds::Matched(state_reader_)},
                                     [this] { return core_.has_goal(); });
}

int PolicyNode::Run() {
  spdlog::info("policy running on domain {} (policy version {})", node_.participant().domain_id(), core_.learner().trained_steps());
  node_.Run();
  const auto& c = core_.counters();
  spdlog::info("policy stopped: {} proposals, {} trained, {} skipped, {} rejected samples, lockstep waits expired: {} for "
               "the goal, {} for the verdict",
               c.proposals, c.trained, c.skipped, core_.rejections().total(), c.goal_timeouts, c.command_timeouts);
  try {
    core_.WriteCheckpoint();
  } catch (const learning::CheckpointError& e) {
    spdlog::error("final checkpoint not written: {}", e.what());
    return 1;
  }
  return 0;
}

void PolicyNode::TryPropose() {
  if (auto proposal = core_.Poll(Clock::now())) {
    proposal->stamp_ns = dds::NowNs();
    if (!proposal_writer_.Write(dds::Encode(*proposal))) spdlog::warn("proposal {} could not be written", proposal->state_seq);
  }
}

void PolicyNode::AfterCommand() {
  if (core_.counters().checkpoint_failures != reported_checkpoint_failures_) {
    reported_checkpoint_failures_ = core_.counters().checkpoint_failures;
    spdlog::warn("checkpoint not written: {}", core_.last_checkpoint_error());
  }
}

loop::HealthReport PolicyNode::HealthReport() const {
  loop::HealthReport report;
  const auto& c = core_.counters();
  const uint64_t malformed = state_reader_.malformed() + goal_reader_.malformed() + command_reader_.malformed();
  report.status = core_.has_goal() && c.checkpoint_failures == 0 ? loop::HealthStatus::kOk : loop::HealthStatus::kDegraded;
  report.processed = c.proposals;
  report.rejected_samples = core_.rejections().total() + malformed + state_reader_.refused();
  report.timeouts = c.goal_timeouts;
  report.latency_us_p50 = core_.propose_time_us().Percentile(50);
  report.latency_us_p99 = core_.propose_time_us().Percentile(99);
  report.detail = "trained=" + std::to_string(core_.learner().trained_steps()) +
                  " skipped=" + std::to_string(core_.learner().skipped_steps()) + " proposals=" + std::to_string(c.proposals) +
                  " unanswered=" + std::to_string(c.unanswered_proposals) + " without_goal=" + std::to_string(c.without_goal) +
                  " checkpoints=" + std::to_string(c.checkpoints_written) + " checkpoint_failures=" +
                  std::to_string(c.checkpoint_failures) + " foreign_states=" + std::to_string(state_reader_.refused()) + " malformed=" + std::to_string(malformed) +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  return report;
}

}  // namespace skyshield::policy
