// policy: the learning controller of paper §IV-B as a service. Proposes an action for every state, trains on
// the steps the shield let through, checkpoints its weights.
#include <cstdint>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "config/scenario_loader.h"
#include "dds/service_runtime.h"
#include "learning/policy_checkpoint.h"
#include "policy_config.h"
#include "policy_node.h"
#include "util/input_error.h"

namespace skyshield::policy {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Skyshield policy: proposes actions from the learning controller and trains it on the shield's verdicts"};
  dds::ServiceOptions options;
  dds::AddServiceOptions(app, options);
  std::string checkpoint_path;
  std::string resume_path;
  const PolicyConfig defaults;
  int64_t checkpoint_every = defaults.checkpoint_every_trained_steps;
  int64_t goal_wait_ms = defaults.lockstep_goal_wait.count();
  int64_t seed = -1;
  app.add_option("--seed", seed, "seeds of this flight: network init S, action sampling S + 1 (default: the scenario's)")
      ->check(CLI::Range(int64_t{0}, INT64_MAX - 1));
  app.add_option("--checkpoint", checkpoint_path, "write checkpoints to this file (periodically and at stop)");
  app.add_option("--checkpoint-every", checkpoint_every, "trained steps between checkpoints")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40));
  app.add_option("--resume", resume_path, "resume from this checkpoint")->check(CLI::ExistingFile);
  app.add_option("--goal-wait-ms", goal_wait_ms, "lockstep: longest wait for the goal in force at a step")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{1}, int64_t{60000}));

  return dds::RunServiceMain("policy", app, options, argc, argv, [&](auto set_stop) {
    const config::Scenario scenario = config::LoadScenarioFile(options.scenario_path);
    PolicyConfig service_config = BuildPolicyConfig(scenario);
    service_config.drone_id = options.drone_id;
    service_config.mode = options.lockstep ? TimingMode::kLockstep : TimingMode::kRealTime;
    service_config.lockstep_goal_wait = std::chrono::milliseconds(goal_wait_ms);
    service_config.checkpoint_path = checkpoint_path;
    service_config.checkpoint_every_trained_steps = checkpoint_every;
    service_config.resume_path = resume_path;
    if (seed >= 0) {
      service_config.learner.policy.init_seed = static_cast<uint64_t>(seed);
      service_config.learner.sampling_seed = static_cast<uint64_t>(seed) + 1;
    }

    std::unique_ptr<PolicyNode> node;
    try {
      node = std::make_unique<PolicyNode>(dds::ParticipantOptionsFor("policy", options), std::move(service_config));
    } catch (const learning::CheckpointError& e) {
      throw util::InputError("--resume", e.what());  // the only checkpoint read at construction
    }
    if (!resume_path.empty()) spdlog::info("resumed from {}", resume_path);
    set_stop([&node] { node->Stop(); });
    const int code = node->Run();
    set_stop(nullptr);  // the node is about to go
    return code;
  });
}

}  // namespace
}  // namespace skyshield::policy

int main(int argc, char** argv) { return skyshield::policy::Main(argc, argv); }
