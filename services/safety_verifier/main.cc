// safety_verifier: the shield as a service (DESIGN §1, §3). Reads state, goal, proposal, bounds and world;
// publishes command.
#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "safety_verifier_config.h"
#include "safety_verifier_node.h"

namespace skyshield {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield safety verifier: zonotope reachability shield with LQR replacement"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  int wait_ms = safety_verifier::SafetyVerifierConfig{}.lockstep_wait.count();
  int staleness_steps = 5;
  app.add_option("--input-wait-ms", wait_ms, "lockstep: wait for proposal(k) and bounds(k)")->check(CLI::Range(1, 60000))->capture_default_str();
  app.add_option("--bounds-staleness-steps", staleness_steps, "bounds older than this many steps are stale")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  return dds::RunServiceMain("safety_verifier", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    safety_verifier::SafetyVerifierConfig config = safety_verifier::BuildSafetyVerifierConfig(
        scenario, options.drone_id, std::chrono::milliseconds(wait_ms), static_cast<uint64_t>(staleness_steps),
        options.lockstep ? safety_verifier::TimingMode::kLockstep : safety_verifier::TimingMode::kRealTime);
    safety_verifier::SafetyVerifierNode node(dds::ParticipantOptionsFor("safety_verifier", options), std::move(config));
    set_stop([&node] { node.Stop(); });
    return node.Run();
  });
}

}  // namespace
}  // namespace skyshield

int main(int argc, char** argv) { return skyshield::Main(argc, argv); }
