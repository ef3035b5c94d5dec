#include "stack_security.h"

#include "dds/service_runtime.h"

namespace skyshield::cli {

void CheckStackSecurityFiles(const LocalStackOptions& options) {
  if (options.security_dir.empty()) return;
  for (const std::string& service : options.run_here.empty() ? options.services : options.run_here) {
    dds::CheckedSecurityFiles(options.security_dir, service);
  }
  if (!options.record_path.empty()) dds::CheckedSecurityFiles(options.security_dir, "record");
}

}  // namespace skyshield::cli
