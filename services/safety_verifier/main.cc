// safety_verifier: the shield as a service (DESIGN §1, §3). Reads state, goal, proposal, bounds and world;
// publishes command.
#include <CLI/CLI.hpp>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "safety_verifier_config.h"
#include "safety_verifier_node.h"

namespace skyshield::safety_verifier {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield safety verifier: zonotope reachability shield with LQR replacement"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  const SafetyVerifierConfig defaults;
  int wait_ms = static_cast<int>(defaults.lockstep_wait.count());
  int staleness_steps = static_cast<int>(defaults.bounds_staleness_steps);
  app.add_option("--input-wait-ms", wait_ms, "lockstep: wait for proposal(k) and bounds(k)")->check(CLI::Range(1, 60000))->capture_default_str();
  app.add_option("--bounds-staleness-steps", staleness_steps, "bounds older than this many steps are stale")
      ->check(CLI::Range(0, 1000))->capture_default_str();

  return dds::RunServiceMain("safety_verifier", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    SafetyVerifierConfig config = BuildSafetyVerifierConfig(
        scenario, options.drone_id, std::chrono::milliseconds(wait_ms), static_cast<uint64_t>(staleness_steps),
        options.lockstep ? TimingMode::kLockstep : TimingMode::kRealTime);

    SafetyVerifierNode node(dds::ParticipantOptionsFor("safety_verifier", options), std::move(config));
    set_stop([&node] { node.Stop(); });
    const int code = node.Run();
    set_stop(nullptr);  // the node is about to go
    return code;
  });
}

}  // namespace
}  // namespace skyshield::safety_verifier

int main(int argc, char** argv) { return skyshield::safety_verifier::Main(argc, argv); }
