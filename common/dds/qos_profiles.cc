#include "dds/qos_profiles.h"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace skyshield::dds {

std::string WriterProfile(const std::string& topic) { return topic + "_writer"; }
std::string ReaderProfile(const std::string& topic) { return topic + "_reader"; }

std::string QosFilePath(QosFile file) {
  const char* override_dir = std::getenv("SKYSHIELD_QOS_DIR");
  const std::string dir = override_dir != nullptr && *override_dir != '\0' ? override_dir : SKYSHIELD_QOS_DIR;
  switch (file) {
    case QosFile::kDefault: return dir + "/default.xml";
    case QosFile::kUdpOnly: return dir + "/udp_only.xml";
    case QosFile::kDiscoveryClient: return dir + "/discovery_client.xml";
  }
  return dir + "/default.xml";
}

std::string ResolveQosFile(const std::string& name_or_path) {
  if (name_or_path.empty() || name_or_path == "default") return QosFilePath(QosFile::kDefault);
  if (name_or_path == "udp_only") return QosFilePath(QosFile::kUdpOnly);
  if (name_or_path == "discovery_client") return QosFilePath(QosFile::kDiscoveryClient);
  if (std::ifstream(name_or_path).good()) return name_or_path;
  throw std::invalid_argument("QoS '" + name_or_path +
                              "' is neither default, udp_only, discovery_client nor a readable XML file");
}

}  // namespace skyshield::dds
