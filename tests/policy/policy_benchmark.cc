// One control step of the policy core: state → proposal (MLP forward pass and sampling), and command → training
// step (LQR teacher, backpropagation, Adam), with the scenario's default 6-64-64-3 network.
#include <benchmark/benchmark.h>

#include "policy/policy_core.h"

namespace skyshield::policy {
namespace {

PolicyConfig Config() {
  PolicyConfig c;
  c.learner.policy = learning::GaussianMlpConfig::ForInputBox(c.quadrotor.HoverInput(), c.quadrotor.InputLower(),
                                                               c.quadrotor.InputUpper());
  return c;
}

void Step(benchmark::State& bench, loop::CommandSource source) {
  PolicyCore core(Config());
  loop::GoalSample goal;
  goal.drone_id = "cf1";
  goal.goal << 0.0, 0.5, 1.0, 0.0, 0.0, 0.0;
  loop::StateSample state;
  state.drone_id = "cf1";
  state.x << 0.02, 0.4, 1.01, 0.0, 0.1, 0.0;
  const auto t = Clock::now();
  uint64_t k = 0;
  for (auto _ : bench) {
    goal.seq = k;  // the mission publishes a goal every step
    core.OnGoal(goal);
    state.seq = k;
    state.sim_time_s = 0.02 * static_cast<double>(k);
    core.OnState(state, t);
    const auto proposal = core.Poll(t);
    if (!proposal) {
      bench.SkipWithError("no proposal");
      break;
    }
    loop::CommandSample command;
    command.drone_id = "cf1";
    command.state_seq = k;
    command.source = source;
    command.u = source == loop::CommandSource::kPolicy ? proposal->u : core.teacher().Command(state.x, goal.goal);
    core.OnCommand(command);
    ++k;
  }
  if (core.rejections().total() != 0) bench.SkipWithError(core.rejections().Summary().c_str());
  bench.counters["trained"] = static_cast<double>(core.counters().trained);
}

void BM_PolicyStepTrained(benchmark::State& bench) { Step(bench, loop::CommandSource::kPolicy); }
void BM_PolicyStepSkipped(benchmark::State& bench) { Step(bench, loop::CommandSource::kBackup); }
BENCHMARK(BM_PolicyStepTrained);
BENCHMARK(BM_PolicyStepSkipped);

}  // namespace
}  // namespace skyshield::policy
