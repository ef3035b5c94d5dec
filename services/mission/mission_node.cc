#include "mission_node.h"

#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"
#include "dds/startup_readiness.h"

namespace skyshield::mission_service {

MissionNode::MissionNode(const dds::Participant::Options& participant, MissionConfig config)
    : core_(config),
      drone_id_(config.drone_id),
      participant_(participant),
      world_writer_(participant_, dds::kWorldTopic),
      goal_writer_(participant_, dds::kGoalTopic),
      health_(participant_, "mission", drone_id_),
      state_reader_(participant_, dds::kStateTopic, [this](msg::State&& m) {
        loop_.Post([this, s = dds::Decode(m)] {
          if (auto goal = core_.OnState(s)) {
            goal->stamp_ns = dds::NowNs();
            goal_writer_.Write(dds::Encode(*goal));
            ++goals_;
          }
        });
      }) {
  loop_.Every(std::chrono::seconds(1), [this] { PublishHealth(); });
  dds::AnnounceReadiness(
      loop_, health_, [this] { return goal_writer_.matched_readers() >= 1 && world_writer_.matched_readers() >= 1 && state_reader_.matched_writers() >= 1; }, [this] { PublishHealth(); });
}

int MissionNode::Run() {
  loop::WorldSample world = core_.World();
  world_writer_.Write(dds::Encode(world));
  loop::GoalSample goal = core_.InitialGoal();
  goal.stamp_ns = dds::NowNs();
  goal_writer_.Write(dds::Encode(goal));
  spdlog::info("mission '{}' running on domain {}: {} obstacles, plan of {} goals", world.scenario_name,
               participant_.domain_id(), world.obstacles.size(), core_.plan().plan_length());
  loop_.Run();
  spdlog::info("mission stopped: {} goals published, plan {}", goals_, core_.complete() ? "complete" : "not complete");
  return 0;
}

void MissionNode::PublishHealth() {
  loop::HealthReport report;
  report.status = loop::HealthStatus::kOk;
  report.processed = goals_;
  report.rejected_samples = core_.rejections().total() + state_reader_.malformed();
  report.detail = "plan_index=" + std::to_string(core_.plan().current().plan_index) +
                  (core_.complete() ? " complete" : "") +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  health_.Publish(std::move(report));
}

}  // namespace skyshield::mission_service
