#include <gtest/gtest.h>

#include "security/governance_document.h"
#include "security/permissions_document.h"

namespace skyshield::security {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The text of the topic rule for `topic`.
std::string RuleOf(const std::string& xml, const std::string& topic) {
  const size_t at = xml.find("<topic_expression>" + topic + "</topic_expression>");
  if (at == std::string::npos) return "";
  return xml.substr(at, xml.find("</topic_rule>", at) - at);
}

TEST(Governance, ProtectsDiscoveryAndLivelinessAndControlsEveryTopic) {
  const std::string xml = GovernanceXml(SkyshieldGovernance(std::nullopt));
  EXPECT_NE(xml.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"), std::string::npos);
  EXPECT_NE(xml.find("<enable_join_access_control>true</enable_join_access_control>"), std::string::npos);
  EXPECT_NE(xml.find("<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"), std::string::npos);
  EXPECT_NE(xml.find("<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>"), std::string::npos);
  EXPECT_NE(xml.find("<rtps_protection_kind>SIGN</rtps_protection_kind>"), std::string::npos);
  EXPECT_NE(xml.find("<id_range><min>0</min><max>232</max></id_range>"), std::string::npos);
  // One rule per topic: the seven loop topics, mocap_pose, health.
  EXPECT_EQ(Count(xml, "<topic_rule>"), 9u);
  EXPECT_EQ(Count(xml, "<enable_read_access_control>true</enable_read_access_control>"), 9u);
  EXPECT_EQ(Count(xml, "<enable_write_access_control>true</enable_write_access_control>"), 9u);
  EXPECT_EQ(Count(xml, "<enable_discovery_protection>true</enable_discovery_protection>"), 9u);
  EXPECT_EQ(Count(xml, "<enable_liveliness_protection>true</enable_liveliness_protection>"), 9u);
  for (const std::string topic :
       {"state", "goal", "action_proposal", "disturbance_bounds", "command", "world", "truth", "mocap_pose"}) {
    const std::string rule = RuleOf(xml, topic);
    EXPECT_NE(rule.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos) << topic;
    EXPECT_NE(rule.find("<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"), std::string::npos) << topic;
  }
  EXPECT_NE(RuleOf(xml, "health").find("<metadata_protection_kind>SIGN</metadata_protection_kind>"), std::string::npos);
  EXPECT_NE(RuleOf(xml, "health").find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
}

TEST(Governance, OneDomainAndBadInput) {
  EXPECT_NE(GovernanceXml(SkyshieldGovernance(17)).find("<id>17</id>"), std::string::npos);
  EXPECT_THROW(GovernanceXml(SkyshieldGovernance(233)), std::invalid_argument);
  GovernanceRules rules = SkyshieldGovernance(std::nullopt);
  rules.topic_rules[0].topic_expression = "a<b";
  EXPECT_THROW(GovernanceXml(rules), std::invalid_argument);
  rules.topic_rules[0].topic_expression = "";
  EXPECT_THROW(GovernanceXml(rules), std::invalid_argument);
}

TEST(Permissions, GrantsExactlyTheTopicsOfTheRowAndDeniesTheRest) {
  const auto t0 = std::chrono::system_clock::from_time_t(1767225600);  // 2026-01-01T00:00:00Z
  const Validity validity{t0, t0 + std::chrono::hours(24)};
  const TopicGrant grant{"safety_verifier", {"command", "health"}, {"state", "goal"}};
  const std::string xml = PermissionsXml(grant, "CN=safety_verifier.cf1, O=Skyshield, C=ZZ", validity, 5);
  EXPECT_NE(xml.find("<grant name=\"safety_verifier\">"), std::string::npos);
  EXPECT_NE(xml.find("<subject_name>CN=safety_verifier.cf1, O=Skyshield, C=ZZ</subject_name>"), std::string::npos);
  EXPECT_NE(xml.find("<not_before>2026-01-01T00:00:00</not_before>"), std::string::npos);
  EXPECT_NE(xml.find("<not_after>2026-01-02T00:00:00</not_after>"), std::string::npos);
  EXPECT_NE(xml.find("<id>5</id>"), std::string::npos);
  // Two rules: the loop topics in the default partition, then health in the identity's own partition.
  ASSERT_EQ(Count(xml, "<allow_rule>"), 2u);
  const size_t second_rule = xml.find("<allow_rule>", xml.find("<allow_rule>") + 1);
  const std::string loop_rule = xml.substr(0, second_rule), health_rule = xml.substr(second_rule);
  const size_t publish = loop_rule.find("<publish>"), subscribe = loop_rule.find("<subscribe>");
  ASSERT_NE(publish, std::string::npos);
  ASSERT_NE(subscribe, std::string::npos);
  const std::string published = loop_rule.substr(publish, subscribe - publish);
  EXPECT_EQ(Count(published, "<topic>"), 1u);
  EXPECT_NE(published.find("<topic>command</topic>"), std::string::npos);
  EXPECT_EQ(Count(loop_rule.substr(subscribe), "<topic>"), 2u);
  EXPECT_EQ(loop_rule.find("<partition"), std::string::npos);
  EXPECT_EQ(Count(health_rule, "<topic>"), 1u);
  EXPECT_NE(health_rule.find("<topic>health</topic>"), std::string::npos);
  EXPECT_NE(health_rule.find("<partition>skyshield.health.safety_verifier</partition>"), std::string::npos);
  EXPECT_EQ(health_rule.find("<subscribe>"), std::string::npos);  // the row does not read health
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
}

TEST(Permissions, HealthReadersSubscribeInEveryServicesPartition) {
  const auto t0 = std::chrono::system_clock::now();
  const std::string xml = PermissionsXml(TopicGrant{"drone_gateway", {"state", "health"}, {"command", "health"}},
                                         "CN=drone_gateway.cf1, O=Skyshield, C=ZZ", Validity{t0, t0 + std::chrono::hours(1)}, 7);
  const std::string health_rule = xml.substr(xml.find("<allow_rule>", xml.find("<allow_rule>") + 1));
  const size_t subscribe = health_rule.find("<subscribe>");
  ASSERT_NE(subscribe, std::string::npos);
  EXPECT_NE(health_rule.substr(0, subscribe).find("<partition>skyshield.health.drone_gateway</partition>"), std::string::npos);
  EXPECT_NE(health_rule.substr(subscribe).find("<partition>skyshield.health.*</partition>"), std::string::npos);
  EXPECT_EQ(HealthPartition("mission"), "skyshield.health.mission");
}

TEST(Permissions, ReadOnlyGrantHasNoPublishRule) {
  const auto t0 = std::chrono::system_clock::now();
  const std::string xml = PermissionsXml(TopicGrant{"top", {}, {"state"}}, "CN=top.cf1, O=Skyshield, C=ZZ",
                                         Validity{t0, t0 + std::chrono::hours(1)}, std::nullopt);
  EXPECT_EQ(xml.find("<publish>"), std::string::npos);
  EXPECT_NE(xml.find("<subscribe>"), std::string::npos);
}

TEST(Permissions, BadInputThrows) {
  const auto t0 = std::chrono::system_clock::now();
  const Validity ok{t0, t0 + std::chrono::hours(1)};
  const TopicGrant grant{"policy", {"action_proposal"}, {}};
  EXPECT_THROW(PermissionsXml(grant, "", ok, std::nullopt), std::invalid_argument);
  EXPECT_THROW(PermissionsXml(grant, "CN=<x>", ok, std::nullopt), std::invalid_argument);
  EXPECT_THROW(PermissionsXml(grant, "CN=p", Validity{t0, t0}, std::nullopt), std::invalid_argument);
  EXPECT_THROW(PermissionsXml(grant, "CN=p", ok, -1), std::invalid_argument);
  EXPECT_THROW(PermissionsXml(TopicGrant{"policy", {"a&b"}, {}}, "CN=p", ok, std::nullopt), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::security
