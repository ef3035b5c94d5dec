#include "security/access_table.h"

#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "dds/qos_profiles.h"

namespace skyshield::security {
namespace {

bool Has(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(AccessTable, TopicsAreTheProjectsTopics) {
  const std::vector<std::string> expected = {dds::kStateTopic,   dds::kGoalTopic,  dds::kProposalTopic, dds::kBoundsTopic,
                                             dds::kCommandTopic, dds::kWorldTopic, dds::kTruthTopic,    dds::kMocapPoseTopic,
                                             dds::kHealthTopic};
  EXPECT_EQ(AllTopics(), expected);
  // The seven loop topics and mocap_pose: encrypted, one writer each.
  EXPECT_EQ(LoopTopics().size(), 8u);
  EXPECT_TRUE(Has(LoopTopics(), "mocap_pose"));
  EXPECT_FALSE(Has(LoopTopics(), "health"));
}

TEST(AccessTable, EveryLoopTopicHasExactlyOneWriterIdentity) {
  const std::map<std::string, std::string> writer = {
      {"state", "drone_gateway"},       {"truth", "drone_gateway"}, {"command", "safety_verifier"},
      {"action_proposal", "policy"},    {"disturbance_bounds", "disturbance_predictor"},
      {"goal", "mission"},              {"world", "mission"},       {"mocap_pose", "mocap"}};
  for (const std::string& topic : LoopTopics()) {
    std::set<std::string> writers;
    for (const TopicGrant& grant : LeastPrivilegeGrants()) {
      if (Has(grant.publish, topic)) writers.insert(grant.identity);
    }
    EXPECT_EQ(writers, std::set<std::string>{writer.at(topic)}) << topic;
  }
}

TEST(AccessTable, MonitoringToolsReadEverythingAndTopWritesNothing) {
  EXPECT_EQ(GrantFor("top").subscribe, AllTopics());
  EXPECT_TRUE(GrantFor("top").publish.empty());
  EXPECT_EQ(GrantFor("record").subscribe, AllTopics());
  EXPECT_EQ(GrantFor("record").publish, std::vector<std::string>{"health"});  // --announce-ready
}

TEST(AccessTable, ServicesReadWhatTheirNodesRead) {
  EXPECT_EQ(GrantFor("drone_gateway").subscribe, (std::vector<std::string>{"command", "goal", "health", "mocap_pose"}));
  EXPECT_EQ(GrantFor("safety_verifier").subscribe,
            (std::vector<std::string>{"state", "goal", "action_proposal", "disturbance_bounds", "world"}));
  EXPECT_FALSE(Has(GrantFor("disturbance_predictor").subscribe, "command"));
  for (const char* service : {"drone_gateway", "policy", "disturbance_predictor", "safety_verifier", "mission"}) {
    EXPECT_TRUE(Has(GrantFor(service).publish, "health")) << service;
  }
}

TEST(AccessTable, TheMocapBridgePublishesOnlyItsPoseAndReadsNothing) {
  EXPECT_EQ(GrantFor("mocap").publish, std::vector<std::string>{"mocap_pose"});
  EXPECT_TRUE(GrantFor("mocap").subscribe.empty());
  for (const TopicGrant& grant : LeastPrivilegeGrants()) {
    const bool reads = Has(grant.subscribe, "mocap_pose");
    const bool should = grant.identity == "drone_gateway" || grant.identity == "record" || grant.identity == "top";
    EXPECT_EQ(reads, should) << grant.identity;
  }
}

TEST(AccessTable, UnknownIdentityThrowsNamingTheKnownOnes) {
  try {
    GrantFor("attacker");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("attacker"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("safety_verifier"), std::string::npos);
  }
  EXPECT_EQ(IdentityNames().size(), 9u);  // five services, record, top, mocap, discovery_server
  EXPECT_TRUE(GrantFor("discovery_server").publish.empty());
  EXPECT_TRUE(GrantFor("discovery_server").subscribe.empty());
}

}  // namespace
}  // namespace skyshield::security
