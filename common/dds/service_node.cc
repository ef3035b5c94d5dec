#include "dds/service_node.h"

#include <spdlog/spdlog.h>

#include "dds/startup_readiness.h"

namespace skyshield::dds {

ServiceNode::ServiceNode(const Participant::Options& participant, std::string service, std::string drone_id)
    : service_(std::move(service)), participant_(participant), health_(participant_, service_, std::move(drone_id)) {
  // A handler that throws is logged once per kind and counted in health; the service stays up.
  loop_.OnFailure([service = service_](const std::string& kind, uint64_t count) {
    spdlog::error("{}: a handler failed ({} so far; further failures of this kind are counted in health, not logged): {}",
                  service, count, kind);
  });
}

void ServiceNode::WakeAtDeadline(util::EventLoop::DeadlineSource next_deadline, util::EventLoop::Task step) {
  loop_.SetDeadline(std::move(next_deadline), std::move(step));
}

void ServiceNode::PublishHealthEvery(std::chrono::nanoseconds period, std::function<loop::HealthReport()> report) {
  report_ = std::move(report);
  loop_.Every(period, [this] { PublishHealth(); });
}

void ServiceNode::PublishHealth() {
  if (!report_) return;
  loop::HealthReport report = report_();
  const uint64_t failures = loop_.failures(), dropped = loop_.dropped();
  if (failures > 0 || dropped > 0) {
    if (!report.detail.empty()) report.detail += "; ";
    report.detail += "handler failures " + std::to_string(failures) + ", dropped samples " + std::to_string(dropped);
  }
  // What the participant knows of its peers (PeerLog): a pair that never authenticated shows here and in `top`.
  const PeerLog& peers = participant_.peer_log();
  if (!report.detail.empty()) report.detail += "; ";
  report.detail += "DDS peers " + std::to_string(peers.peers());
  if (peers.authenticated() > 0 || peers.refused() > 0) {
    report.detail += " (authenticated " + std::to_string(peers.authenticated()) + ", refused " + std::to_string(peers.refused()) + ")";
  }
  health_.Publish(report);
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
