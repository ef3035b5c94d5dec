#include "mission_node.h"

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"

namespace skyshield::mission_service {

MissionNode::MissionNode(const dds::Participant::Options& participant, MissionConfig config)
    : node_(participant, "mission", config.drone_id),
      core_(config),
      world_writer_(node_.participant(), dds::kWorldTopic),
      goal_writer_(node_.participant(), dds::kGoalTopic),
      state_reader_(node_, dds::kStateTopic, [this](const loop::StateSample& s) { OnState(s); }) {
  node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
  node_.AnnounceReadinessWhenMatched({dds::Matched(goal_writer_), dds::Matched(world_writer_), dds::Matched(state_reader_)});
}

void MissionNode::OnState(const loop::StateSample& state) {
  if (auto goal = core_.OnState(state)) {
    goal->stamp_ns = dds::NowNs();
    goal_writer_.Write(dds::Encode(*goal));
    ++goals_;
  }
}

int MissionNode::Run() {
  loop::WorldSample world = core_.World();
  world_writer_.Write(dds::Encode(world));
  loop::GoalSample goal = core_.InitialGoal();
  goal.stamp_ns = dds::NowNs();
  goal_writer_.Write(dds::Encode(goal));
  spdlog::info("mission '{}' running on domain {}: {} obstacles, plan of {} goals", world.scenario_name,
               node_.participant().domain_id(), world.obstacles.size(), core_.plan().plan_length());
  node_.Run();
  spdlog::info("mission stopped: {} goals published, plan {}", goals_, core_.complete() ? "complete" : "not complete");
  return 0;
}

loop::HealthReport MissionNode::HealthReport() const {
  loop::HealthReport report;
  report.status = loop::HealthStatus::kOk;
  report.processed = goals_;
  report.rejected_samples = core_.rejections().total() + state_reader_.malformed() + state_reader_.refused();
  report.detail = "plan_index=" + std::to_string(core_.plan().current().plan_index) +
                  (core_.complete() ? " complete" : "") + " foreign_states=" + std::to_string(state_reader_.refused()) +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  return report;
}

}  // namespace skyshield::mission_service
