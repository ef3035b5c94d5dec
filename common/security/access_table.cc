#include "security/access_table.h"

#include <stdexcept>

namespace skyshield::security {

const std::vector<std::string>& AllTopics() {
  static const std::vector<std::string> topics = {"state", "goal",  "action_proposal", "disturbance_bounds", "command",
                                                  "world", "truth", "mocap_pose",      "health"};
  return topics;
}

const std::vector<std::string>& LoopTopics() {
  static const std::vector<std::string> topics(AllTopics().begin(), AllTopics().end() - 1);
  return topics;
}

const std::vector<TopicGrant>& LeastPrivilegeGrants() {
  // The readers and writers each node creates (services/*/*_node.cc, common/dds/health_publisher.cc,
  // services/skyshield/all_topic_readers.h, record_command.cc).
  static const std::vector<TopicGrant> grants = {
      {"drone_gateway", {"state", "truth", "health"}, {"command", "goal", "health", "mocap_pose"}},
      {"policy", {"action_proposal", "health"}, {"state", "goal", "command"}},
      {"disturbance_predictor", {"disturbance_bounds", "health"}, {"state"}},
      {"safety_verifier", {"command", "health"}, {"state", "goal", "action_proposal", "disturbance_bounds", "world"}},
      {"mission", {"goal", "world", "health"}, {"state"}},
      {"record", {"health"}, AllTopics()},
      {"top", {}, AllTopics()},
      // A motion-capture bridge (README "Flying a real Crazyflie"): the drone's pose, nothing else; no health.
      {"mocap", {"mocap_pose"}, {}},
      // A Fast DDS discovery server relays discovery only: it must authenticate, and needs no topic.
      {"discovery_server", {}, {}},
  };
  return grants;
}

std::string HealthPartition(const std::string& identity) { return "skyshield.health." + identity; }

std::vector<std::string> IdentityNames() {
  std::vector<std::string> names;
  for (const TopicGrant& grant : LeastPrivilegeGrants()) names.push_back(grant.identity);
  return names;
}

const TopicGrant& GrantFor(const std::string& identity) {
  for (const TopicGrant& grant : LeastPrivilegeGrants()) {
    if (grant.identity == identity) return grant;
  }
  std::string known;
  for (const std::string& name : IdentityNames()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("no identity '" + identity + "' in the access table (known: " + known + ")");
}

}  // namespace skyshield::security
