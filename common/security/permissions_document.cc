#include "security/permissions_document.h"

#include <ctime>
#include <sstream>
#include <stdexcept>

namespace skyshield::security {

std::string PermissionsTime(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

namespace {

/// A <publish> or <subscribe> criterion: the topics, and the partitions if any (none: the default, empty one).
std::string TopicsXml(const char* element, const std::vector<std::string>& topics, const std::string& partition = "") {
  if (topics.empty()) return "";
  std::ostringstream out;
  out << "        <" << element << ">\n          <topics>\n";
  for (const std::string& topic : topics) {
    RequirePlainXmlText(topic, "topic");
    out << "            <topic>" << topic << "</topic>\n";
  }
  out << "          </topics>\n";
  if (!partition.empty()) {
    RequirePlainXmlText(partition, "partition");
    out << "          <partitions>\n            <partition>" << partition << "</partition>\n          </partitions>\n";
  }
  out << "        </" << element << ">\n";
  return out.str();
}

std::vector<std::string> Without(const std::vector<std::string>& topics, const std::string& topic) {
  std::vector<std::string> out;
  for (const std::string& t : topics) {
    if (t != topic) out.push_back(t);
  }
  return out;
}

bool Has(const std::vector<std::string>& topics, const std::string& topic) {
  for (const std::string& t : topics) {
    if (t == topic) return true;
  }
  return false;
}

}  // namespace

std::string PermissionsXml(const TopicGrant& grant, const std::string& subject_name, const Validity& validity,
                           DomainSelection domain) {
  RequirePlainXmlText(grant.identity, "identity");
  RequirePlainXmlText(subject_name, "subject name");
  if (validity.not_after <= validity.not_before) {
    throw std::invalid_argument("validity: not_after " + PermissionsTime(validity.not_after) + " is not after not_before " +
                                PermissionsTime(validity.not_before));
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
      << "    <grant name=\"" << grant.identity << "\">\n"
      << "      <subject_name>" << subject_name << "</subject_name>\n"
      << "      <validity>\n"
      << "        <not_before>" << PermissionsTime(validity.not_before) << "</not_before>\n"
      << "        <not_after>" << PermissionsTime(validity.not_after) << "</not_after>\n"
      << "      </validity>\n"
      << "      <allow_rule>\n"
      << DomainsXml(domain, 8)
      << TopicsXml("publish", Without(grant.publish, kHealthTopicName))
      << TopicsXml("subscribe", Without(grant.subscribe, kHealthTopicName))
      << "      </allow_rule>\n";
  // health in a rule of its own: Fast DDS checks an endpoint's partitions against every criterion of the first
  // rule that names its topic (Permissions.cpp check_rule), so a partition granted beside the loop topics would
  // be granted to them too.
  const bool publishes_health = Has(grant.publish, kHealthTopicName);
  const bool reads_health = Has(grant.subscribe, kHealthTopicName);
  if (publishes_health || reads_health) {
    out << "      <allow_rule>\n"
        << DomainsXml(domain, 8)
        << (publishes_health ? TopicsXml("publish", {kHealthTopicName}, HealthPartition(grant.identity)) : std::string())
        << (reads_health ? TopicsXml("subscribe", {kHealthTopicName}, kHealthReadPartition) : std::string())
        << "      </allow_rule>\n";
  }
  out
      << "      <default>DENY</default>\n"
      << "    </grant>\n"
      << "  </permissions>\n"
      << "</dds>\n";
  return out.str();
}

}  // namespace skyshield::security
