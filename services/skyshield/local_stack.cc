#include "local_stack.h"

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include "stop_request.h"

namespace skyshield::cli {
namespace {

std::filesystem::path SelfDirectory() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return std::filesystem::current_path();
  buffer[n] = '\0';
  return std::filesystem::path(buffer).parent_path();
}

}  // namespace

std::string ServiceExecutable(const std::string& name, const std::string& bin_dir) {
  if (const char* env = std::getenv("SKYSHIELD_BIN_DIR"); env != nullptr && *env != '\0') {
    return (std::filesystem::path(env) / name).string();
  }
  if (!bin_dir.empty()) {
    const std::filesystem::path tree = std::filesystem::path(bin_dir) / name / name;
    return std::filesystem::exists(tree) ? tree.string() : (std::filesystem::path(bin_dir) / name).string();
  }
  const std::filesystem::path self = SelfDirectory();
  // Build tree: <build>/services/skyshield/skyshield and <build>/services/<name>/<name>.
  const std::filesystem::path sibling = self.parent_path() / name / name;
  if (std::filesystem::exists(sibling)) return sibling.string();
  return (self / name).string();  // installed flat
}

LocalStack::LocalStack(LocalStackOptions options) : options_(std::move(options)) {
  if (options_.log_dir.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "skyshield-up-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a log directory");
    log_dir_ = pattern;
  } else {
    std::filesystem::create_directories(options_.log_dir);
    log_dir_ = options_.log_dir;
  }
}

LocalStack::~LocalStack() { Stop(); }

std::vector<std::string> LocalStack::ServiceArgs(const std::string& name) const {
  std::vector<std::string> args = {"--scenario", options_.scenario_path, "--drone-id", options_.drone_id,
                                   "--domain", std::to_string(options_.domain_id), "--qos", options_.qos,
                                   "--log-level", options_.log_level, options_.lockstep ? "--lockstep" : "--real-time"};
  if (name == "disturbance_predictor") {
    switch (options_.mode) {
      case config::ShieldMode::kRestrictive: args.push_back("--restrictive"); break;
      case config::ShieldMode::kLearned: args.push_back("--learned"); break;
      case config::ShieldMode::kFixedBox: args.push_back("--fixed-box"); break;
      case config::ShieldMode::kLearnedCalibrated: args.push_back("--learned-calibrated"); break;
    }
  }
  if (!options_.security_dir.empty()) {
    args.push_back("--security");
    args.push_back(options_.security_dir);
  }
  if (options_.rt_priority > 0) {
    args.push_back("--rt-priority");
    args.push_back(std::to_string(options_.rt_priority));
  }
  if ((name == "drone_gateway" || name == "policy") && options_.seed) {
    args.push_back("--seed");
    args.push_back(std::to_string(*options_.seed));
  }
  const auto extra = options_.extra_args.find(name);
  const auto has_extra = [&](const char* flag) {
    return extra != options_.extra_args.end() && std::find(extra->second.begin(), extra->second.end(), flag) != extra->second.end();
  };
  // With a recorder, state(0) also waits for it (its readiness and its state reader), then 200 ms more: its
  // readiness proves its readers matched, and a writer's side of the match (which decides whether a sample
  // reaches it) can trail by a few ms, while a history of 1 keeps only the newest sample of a topic.
  if (name == "drone_gateway") {
    std::vector<std::string> services;
    for (const std::string& service : options_.services) {
      if (service != "drone_gateway") services.push_back(service);
    }
    const bool recording = !options_.record_path.empty();
    if (!has_extra("--wait-readers")) {
      args.push_back("--wait-readers");
      args.push_back(std::to_string(services.size() + (recording ? 1 : 0) + static_cast<size_t>(std::max(0, options_.extra_state_readers))));
    }
    if (recording && !has_extra("--wait-for")) {
      std::string joined = "record";
      for (const std::string& service : services) joined += "," + service;
      args.push_back("--wait-for");
      args.push_back(joined);
    }
    if (recording && !has_extra("--startup-settle-ms")) {
      args.push_back("--startup-settle-ms");
      args.push_back("200");
    }
  }
  if (extra != options_.extra_args.end()) args.insert(args.end(), extra->second.begin(), extra->second.end());
  return args;
}

void LocalStack::StartService(const std::string& name) {
  util::ProcessSupervisor::Spec spec;
  spec.name = name;
  spec.executable = ServiceExecutable(name, options_.bin_dir);
  spec.args = ServiceArgs(name);
  spec.log_path = log_dir_ + "/" + name + ".log";
  const pid_t pid = supervisor_.Start(spec);
  if (name == "drone_gateway") SetEmergencyStopTarget(pid);  // a second stop request reaches it (stop_request.h)
}

void LocalStack::Start() {
  if (!options_.record_path.empty()) {
    util::ProcessSupervisor::Spec spec;
    spec.name = "record";
    spec.executable = ServiceExecutable("skyshield", options_.bin_dir);
    spec.args = {"record", "--scenario", options_.scenario_path, "--out", options_.record_path, "--domain",
                 std::to_string(options_.domain_id), "--drone-id", options_.drone_id, "--qos", options_.qos,
                 "--mode", config::ShieldModeName(options_.mode), "--until-complete", options_.lockstep ? "--lockstep" : "--real-time",
                 "--announce-ready"};
    if (options_.seed) {
      spec.args.push_back("--seed");
      spec.args.push_back(std::to_string(*options_.seed));
    }
    if (!options_.security_dir.empty()) {
      spec.args.push_back("--security");
      spec.args.push_back(options_.security_dir);
    }
    spec.log_path = log_dir_ + "/record.log";
    supervisor_.Start(spec);
  }
  for (const std::string& name : options_.services) {
    const bool here = options_.run_here.empty() ||
                      std::find(options_.run_here.begin(), options_.run_here.end(), name) != options_.run_here.end();
    if (here) {
      StartService(name);
      started_.push_back(name);
    }
  }
}

std::vector<std::string> ParseServiceList(const std::string& list, const std::vector<std::string>& known) {
  std::vector<std::string> out;
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string names;
      for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
      throw std::invalid_argument("--services: unknown service '" + name + "' (one of " + names + ")");
    }
    if (std::find(out.begin(), out.end(), name) != out.end()) {
      throw std::invalid_argument("--services: '" + name + "' listed twice");
    }
    out.push_back(name);
    begin = end + 1;
  }
  return out;
}

std::vector<util::ProcessSupervisor::Exit> LocalStack::WaitForFlight(std::chrono::milliseconds timeout) {
  std::vector<util::ProcessSupervisor::Exit> exits;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto exit = supervisor_.WaitAny(std::chrono::milliseconds(100));
    if (!exit) continue;
    exits.push_back(*exit);
    if (exit->name == "drone_gateway") SetEmergencyStopTarget(0);
    // The gateway ends the flight. A peer that died is reported, and the gateway keeps flying (its fail-safe).
    if (exit->name == "drone_gateway" || FlightOver()) break;
  }
  return exits;
}

bool LocalStack::FlightOver() const {
  for (const std::string& name : supervisor_.running_names()) {
    if (name == "drone_gateway") return false;
  }
  if (std::find(started_.begin(), started_.end(), "drone_gateway") != started_.end()) return true;  // it exited
  for (const std::string& name : supervisor_.running_names()) {
    if (name != "record") return false;
  }
  return true;
}

std::vector<util::ProcessSupervisor::Exit> LocalStack::Stop() {
  std::vector<util::ProcessSupervisor::Exit> exits;
  // The gateway first: it lands on SIGTERM (DroneGatewayConfig::max_landing_s bounds it) while its peers still run,
  // so the flight ends `landed after stop requested`, not in the fail-safe landing a gateway without its verifier
  // begins after `--failsafe-land-after-s`. Give it the time to.
  if (supervisor_.running("drone_gateway")) {
    if (auto exit = supervisor_.Stop("drone_gateway", std::chrono::milliseconds(35000))) exits.push_back(*exit);
    SetEmergencyStopTarget(0);
  }
  // Then the other services, the last started first; the recorder, started first, last of all.
  std::vector<std::string> names = supervisor_.running_names();
  for (auto it = names.rbegin(); it != names.rend(); ++it) {
    if (*it == "record") continue;
    if (auto exit = supervisor_.Stop(*it, std::chrono::milliseconds(5000))) exits.push_back(*exit);
  }
  if (supervisor_.running("record")) {
    // The recorder stops by itself once the plan completed; give it a moment to write the tail.
    if (auto exit = supervisor_.WaitAny(std::chrono::seconds(3))) {
      exits.push_back(*exit);
    } else if (auto stopped = supervisor_.Stop("record")) {
      exits.push_back(*stopped);
    }
  }
  return exits;
}

}  // namespace skyshield::cli
