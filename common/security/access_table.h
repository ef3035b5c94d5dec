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

/// Every topic of the system (README "The distributed system"): the loop topics, then `health`.
const std::vector<std::string>& AllTopics();
/// The loop topics, whose data and metadata the governance encrypts (every topic but `health`).
const std::vector<std::string>& LoopTopics();

/// The least-privilege table: one row per identity, the five services in the order of README's table, then the
/// monitoring tools `record` and `top`, and `discovery_server` (a Fast DDS discovery server, no topic). Each topic of the loop has exactly one writer identity; every service
/// and `record` (its readiness announcement) may publish `health`, since access control cannot restrict the
/// key (drone id, service) a writer uses; `top` publishes nothing.
const std::vector<TopicGrant>& LeastPrivilegeGrants();

/// The names of the table's identities, in its order.
std::vector<std::string> IdentityNames();

/// The row of `identity`.
/// @throws std::invalid_argument if `identity` is not in the table (the message lists the identities).
const TopicGrant& GrantFor(const std::string& identity);

}  // namespace skyshield::security
