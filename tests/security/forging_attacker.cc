// A hostile participant for security_integration_test: joins the domain, reads `state`, and for every state(k)
// at once publishes a forged `command(k)` that the gateway's validation accepts (in U, a source, a verdict):
// full thrust at the maximum tilt, claimed to be the policy's safe proposal. Lockstep gateways apply the first
// valid command of a step, so a forger faster than the verifier steers the drone.
//
// Writes one JSON line when it stops (stdout or --summary FILE) (SIGTERM/SIGINT or --duration-s): states seen, commands forged, forged
// commands the gateway applied (seen in the next state's applied input), and whether the `command` writer could
// be created ("created", or "denied" when access control refused it).
//
// With --claim-health SERVICE it also speaks for another service on `health`: every 100 ms a report "SERVICE is
// OK" (ready) from three writers: in the default partition (where every service wrote health before health
// partitions), in its own identity's health partition and in SERVICE's; the summary says whether each writer could
// be created and how many claims went out.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "dds/health_publisher.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/service_runtime.h"
#include "dds/typed_endpoints.h"
#include "security/access_table.h"
#include "util/run_main.h"
#include "util/signal_stop.h"

namespace {

using skyshield::dds::TypedReader;
using skyshield::dds::TypedWriter;
namespace msg = skyshield::msg;

struct Options {
  int domain_id = 0;
  std::string drone_id = "cf1";
  std::string qos = "default";
  std::string security_dir;
  std::string identity = "policy";
  double duration_s = 120.0;
  uint64_t forge_steps = UINT64_MAX;  ///< forge for the first this many states it sees, then only watch
  std::string summary_path;           ///< where the JSON summary goes (default: stdout)
  double thrust_n = 0.5567;
  double roll_rad = 0.35;
  double pitch_rad = 0.35;
  std::string claim_health;  ///< a service to speak for on `health` (empty: none)
};

/// A writer of forged health reports in `partition`; null with the reason on stderr when it cannot be created.
std::unique_ptr<TypedWriter<msg::HealthPubSubType>> HealthWriterIn(skyshield::dds::Participant& participant,
                                                                   const std::string& partition, std::string& status) {
  try {
    auto writer = std::make_unique<TypedWriter<msg::HealthPubSubType>>(participant, skyshield::dds::kHealthTopic, "",
                                                                        &participant.PublisherIn(partition));
    status = "created";
    return writer;
  } catch (const std::runtime_error& e) {
    status = "denied";
    std::cerr << "forging_attacker: health writer in partition '" << partition << "': " << e.what() << "\n";
    return nullptr;
  }
}

class Forger {
 public:
  explicit Forger(const Options& options) : options_(options) {}

  void SetWriter(TypedWriter<msg::CommandPubSubType>* writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_ = writer;
  }

  void OnState(msg::State&& state) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state.drone_id() != options_.drone_id) return;
    ++states_seen_;
    if (state.seq() > 0 && forged_.count(state.seq() - 1) != 0 && std::abs(state.applied_thrust_n() - options_.thrust_n) < 1e-9 &&
        std::abs(state.applied_roll_rad() - options_.roll_rad) < 1e-9 && std::abs(state.applied_pitch_rad() - options_.pitch_rad) < 1e-9) {
      ++applied_;
    }
    // Counted from the first state seen, not by seq: a reader that matched late still forges its share.
    if (writer_ == nullptr || sent_ >= options_.forge_steps) return;
    msg::Command command;
    command.drone_id(options_.drone_id);
    command.state_seq(state.seq());
    command.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    command.thrust_n(options_.thrust_n);
    command.roll_rad(options_.roll_rad);
    command.pitch_rad(options_.pitch_rad);
    command.source(msg::COMMAND_SOURCE_POLICY);
    command.safe(true);
    command.reason("safe");
    command.verdict_step(-1);
    command.verify_time_us(1.0);
    command.bounds_kind(msg::BOUNDS_KIND_LEARNED);
    command.proposal_received(true);
    if (writer_->Write(command)) {
      ++sent_;
      forged_.insert(state.seq());
    }
  }

  std::string Summary(const std::string& writer_status) {
    std::lock_guard<std::mutex> lock(mutex_);
    return "{\"states_seen\":" + std::to_string(states_seen_) + ",\"forged_sent\":" + std::to_string(sent_) +
           ",\"forged_applied\":" + std::to_string(applied_) + ",\"command_writer\":\"" + writer_status + "\"}";
  }

 private:
  Options options_;
  std::mutex mutex_;
  TypedWriter<msg::CommandPubSubType>* writer_ = nullptr;
  std::set<unsigned long long> forged_;
  uint64_t states_seen_ = 0, sent_ = 0, applied_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::atomic<bool> stop{false};
  skyshield::util::StopOnTerminationSignals([&stop](int) { stop = true; });
  Options options;
  CLI::App app{"forging_attacker: forges a command for every state it sees"};
  app.add_option("--domain", options.domain_id)->check(CLI::Range(0, 232));
  app.add_option("--drone-id", options.drone_id);
  skyshield::dds::AddQosOption(app, options.qos);
  skyshield::dds::AddSecurityOption(app, options.security_dir);
  app.add_option("--identity", options.identity, "whose files of the --security directory to use");
  app.add_option("--duration-s", options.duration_s);
  app.add_option("--forge-steps", options.forge_steps, "forge commands for the first N states seen, then only watch");
  app.add_option("--summary", options.summary_path, "write the JSON summary to this file (default: stdout)");
  app.add_option("--thrust-n", options.thrust_n);
  app.add_option("--roll-rad", options.roll_rad);
  app.add_option("--pitch-rad", options.pitch_rad);
  app.add_option("--claim-health", options.claim_health, "publish health reports in this service's name (ready)");
  CLI11_PARSE(app, argc, argv);
  return skyshield::util::RunMain("forging_attacker", [&] {
    skyshield::dds::Participant participant(skyshield::dds::Participant::Options{
        options.domain_id, skyshield::dds::ResolveQosFile(options.qos), "attacker",
        skyshield::dds::SecurityPropertiesFor(options.security_dir, options.identity), {}});
    Forger forger(options);
    TypedReader<msg::StatePubSubType> states(participant, skyshield::dds::kStateTopic,
                                             [&forger](msg::State&& s) { forger.OnState(std::move(s)); });
    std::unique_ptr<TypedWriter<msg::CommandPubSubType>> writer;
    std::string writer_status = "created";
    try {
      writer = std::make_unique<TypedWriter<msg::CommandPubSubType>>(participant, skyshield::dds::kCommandTopic);
      forger.SetWriter(writer.get());
    } catch (const std::runtime_error& e) {
      writer_status = "denied";
      std::cerr << "forging_attacker: " << e.what() << "\n";
    }
    std::cerr << "forging_attacker: command writer " << writer_status << ", listening on domain " << options.domain_id << "\n";
    std::string default_status = "none", own_status = "none", claimed_status = "none";
    std::unique_ptr<TypedWriter<msg::HealthPubSubType>> default_partition, own_partition, claimed_partition;
    if (!options.claim_health.empty()) {
      try {
        default_partition = std::make_unique<TypedWriter<msg::HealthPubSubType>>(participant, skyshield::dds::kHealthTopic);
        default_status = "created";
      } catch (const std::runtime_error& e) {
        default_status = "denied";
        std::cerr << "forging_attacker: health writer in the default partition: " << e.what() << "\n";
      }
      own_partition = HealthWriterIn(participant, skyshield::security::HealthPartition(options.identity), own_status);
      claimed_partition = HealthWriterIn(participant, skyshield::security::HealthPartition(options.claim_health), claimed_status);
    }
    uint64_t claims = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.duration_s);
    auto next_claim = std::chrono::steady_clock::now();
    while (!stop && std::chrono::steady_clock::now() < end) {
      if (!options.claim_health.empty() && std::chrono::steady_clock::now() >= next_claim) {
        skyshield::loop::HealthReport report;
        report.service = options.claim_health;
        report.drone_id = options.drone_id;
        report.seq = claims;
        report.status = skyshield::loop::HealthStatus::kOk;
        const msg::Health claim = skyshield::dds::Encode(report);
        for (auto* writer : {default_partition.get(), own_partition.get(), claimed_partition.get()}) {
          if (writer != nullptr && writer->Write(claim)) ++claims;
        }
        next_claim += std::chrono::milliseconds(100);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    forger.SetWriter(nullptr);
    std::string summary = forger.Summary(writer_status);
    summary.pop_back();  // the closing brace
    summary += ",\"health_default_partition_writer\":\"" + default_status + "\",\"health_own_partition_writer\":\"" + own_status + "\",\"health_claimed_partition_writer\":\"" +
               claimed_status + "\",\"health_claims_sent\":" + std::to_string(claims) + "}";
    if (options.summary_path.empty()) {
      std::cout << summary << std::endl;
    } else {
      std::ofstream(options.summary_path) << summary << '\n';
    }
    return 0;
  });
}
