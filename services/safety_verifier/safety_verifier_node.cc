#include "safety_verifier_node.h"

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"
#include "dds/startup_readiness.h"

namespace skyshield::safety_verifier {

SafetyVerifierNode::SafetyVerifierNode(const dds::Participant::Options& participant, SafetyVerifierConfig config)
    : core_(std::move(config)),
      participant_(participant),
      command_writer_(participant_, dds::kCommandTopic),
      health_(participant_, "safety_verifier", core_.drone_id()),
      world_reader_(participant_, dds::kWorldTopic,
                    [this](msg::World&& m) { loop_.Post([this, s = dds::Decode(m)] { core_.OnWorld(s); TryDecide(); }); }),
      goal_reader_(participant_, dds::kGoalTopic,
                   [this](msg::Goal&& m) { loop_.Post([this, s = dds::Decode(m)] { core_.OnGoal(s); TryDecide(); }); }),
      proposal_reader_(participant_, dds::kProposalTopic, [this](msg::ActionProposal&& m) {
        loop_.Post([this, s = dds::Decode(m)] { core_.OnProposal(s); TryDecide(); });
      }),
      bounds_reader_(participant_, dds::kBoundsTopic, [this](msg::DisturbanceBounds&& m) {
        loop_.Post([this, s = dds::Decode(m)] { core_.OnBounds(s); TryDecide(); });
      }),
      state_reader_(participant_, dds::kStateTopic, [this](msg::State&& m) {
        loop_.Post([this, s = dds::Decode(m)] {
          core_.OnState(s, Clock::now());
          TryDecide();
        });
      }) {
  loop_.Every(std::chrono::milliseconds(1), [this] { TryDecide(); });
  loop_.Every(std::chrono::seconds(1), [this] { PublishHealth(); });
  dds::AnnounceReadiness(
      loop_, health_, [this] { return command_writer_.matched_readers() >= 1 && state_reader_.matched_writers() >= 1 &&
                                          goal_reader_.matched_writers() >= 1 && proposal_reader_.matched_writers() >= 1 &&
                                          bounds_reader_.matched_writers() >= 1 && world_reader_.matched_writers() >= 1 &&
                                          core_.has_world() && core_.has_goal(); }, [this] { PublishHealth(); });
}

int SafetyVerifierNode::Run() {
  spdlog::info("safety verifier running on domain {}", participant_.domain_id());
  loop_.Run();
  spdlog::info("safety verifier stopped: {} commands, {} safe, {} replaced, {} rejected samples", core_.counters().commands,
               core_.counters().safe, core_.counters().replaced, core_.rejections().total());
  return 0;
}

void SafetyVerifierNode::TryDecide() {
  if (auto command = core_.Poll(Clock::now())) {
    command->stamp_ns = dds::NowNs();
    if (!command_writer_.Write(dds::Encode(*command))) spdlog::warn("command {} could not be written", command->state_seq);
  }
}

void SafetyVerifierNode::PublishHealth() {
  loop::HealthReport report;
  const auto& c = core_.counters();
  const uint64_t malformed = state_reader_.malformed() + goal_reader_.malformed() + proposal_reader_.malformed() +
                             bounds_reader_.malformed() + world_reader_.malformed();
  report.status = core_.has_world() ? loop::HealthStatus::kOk : loop::HealthStatus::kDegraded;
  report.processed = c.commands;
  report.rejected_samples = core_.rejections().total() + malformed;
  report.timeouts = c.timeouts;
  report.latency_us_p50 = core_.verify_time_us().Percentile(50);
  report.latency_us_p99 = core_.verify_time_us().Percentile(99);
  report.detail = "safe=" + std::to_string(c.safe) + " replaced=" + std::to_string(c.replaced) +
                  " no_proposal=" + std::to_string(c.missing_proposals) + " worst_case=" + std::to_string(c.worst_case_fallbacks) +
                  " malformed=" + std::to_string(malformed) + (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  health_.Publish(std::move(report));
}

}  // namespace skyshield::safety_verifier
