#pragma once

#include <string>
#include <vector>

namespace skyshield::security {

/// What one identity (a service or a tool) may publish and subscribe to: its row of the least-privilege
/// table (README "Security"), from which its permissions document is made.
struct TopicGrant {
  std::string identity;                ///< service or tool name, e.g. "safety_verifier", "record"
  std::vector<std::string> publish;    ///< topics it may write
  std::vector<std::string> subscribe;  ///< topics it may read
};

/// Every topic of the system (README "The distributed system"): the loop topics, `mocap_pose`, then `health`.
const std::vector<std::string>& AllTopics();
/// Every topic but `health`: the loop topics and `mocap_pose`, each with exactly one writer identity, whose data
/// and metadata the governance encrypts.
const std::vector<std::string>& LoopTopics();

/// The least-privilege table: one row per identity, the five services in the order of README's table, then the
/// monitoring tools `record` and `top`, `mocap` (a motion-capture bridge: `mocap_pose` only, which the gateway
/// reads), and `discovery_server` (a Fast DDS discovery server, no topic). Each topic of the loop has exactly one writer identity; every service
/// and `record` (its readiness announcement) may publish `health`, each in its own partition (HealthPartition):
/// access control cannot restrict the key (drone id, service) a writer uses, but it does restrict its partition;
/// `top` publishes nothing.
const std::vector<TopicGrant>& LeastPrivilegeGrants();

/// The DDS partition in which `identity` publishes `health`: "skyshield.health.<identity>". Each identity's
/// permissions allow `health` only in its own partition, and every health reader takes a report only from a writer
/// in the partition of the service the report names (dds::HealthReader): with DDS Security, a participant cannot
/// speak for another service (access control checks a writer's partitions against its certificate's grant, locally
/// and at every remote reader, Fast DDS Permissions::check_remote_datawriter).
std::string HealthPartition(const std::string& identity);
/// The partition expression health readers subscribe in: every identity's health partition.
inline constexpr const char* kHealthReadPartition = "skyshield.health.*";
/// The topic whose writers are bound to a partition per identity.
inline constexpr const char* kHealthTopicName = "health";

/// The names of the table's identities, in its order.
std::vector<std::string> IdentityNames();

/// The row of `identity`.
/// @throws std::invalid_argument if `identity` is not in the table (the message lists the identities).
const TopicGrant& GrantFor(const std::string& identity);

}  // namespace skyshield::security
