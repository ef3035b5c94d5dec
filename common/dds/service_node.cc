#include "dds/service_node.h"

#include "dds/startup_readiness.h"

namespace skyshield::dds {

ServiceNode::ServiceNode(const Participant::Options& participant, std::string service, std::string drone_id)
    : service_(std::move(service)), participant_(participant), health_(participant_, service_, std::move(drone_id)) {}

void ServiceNode::WakeAtDeadline(util::EventLoop::DeadlineSource next_deadline, util::EventLoop::Task step) {
  loop_.SetDeadline(std::move(next_deadline), std::move(step));
}

void ServiceNode::PublishHealthEvery(std::chrono::nanoseconds period, std::function<loop::HealthReport()> report) {
  report_ = std::move(report);
  loop_.Every(period, [this] { PublishHealth(); });
}

void ServiceNode::PublishHealth() {
  if (report_) health_.Publish(report_());
}

void ServiceNode::AnnounceReadinessWhenMatched(std::vector<MatchCheck> endpoints, std::function<bool()> also) {
  AnnounceReadiness(
      loop_, health_,
      [endpoints = std::move(endpoints), also = std::move(also)] {
        for (const MatchCheck& matched : endpoints) {
          if (!matched()) return false;
        }
        return !also || also();
      },
      [this] { PublishHealth(); });
}

}  // namespace skyshield::dds
