// Per-control-step cost of the learning side (N = 10, default sizes):
//   BM_DluObserveAndPredict  DLU online update (measure w, train 3×2 regressors) + bounds
//   BM_PolicyPropose         MLP forward + sample
//   BM_PolicyTrainStep       MLP loss, backpropagation and Adam step
//   BM_LearningControlStep   all three, as one control step runs them
//
//   cmake --build build-learning --target learning_benchmark && build-learning/tests/learning/learning_benchmark

#include <benchmark/benchmark.h>

#include "learning/disturbance_learning_unit.h"
#include "learning/learning_controller.h"
#include "synthetic_flight.h"

namespace skyshield::learning {
namespace {

constexpr int kFlightSteps = 4000;

const testing::SyntheticFlight& Flight() {
  static const testing::SyntheticFlight f = testing::SimulateSyntheticFlight(kFlightSteps, 1);
  return f;
}

DluConfig BenchConfig(int horizon) {
  DluConfig cfg;
  cfg.horizon = horizon;
  testing::SetSyntheticEnvelope(&cfg);
  return cfg;
}

// A DLU already past warm-up, driven over the flight in a loop.
struct WarmDlu {
  explicit WarmDlu(int horizon)
      : dlu(BenchConfig(horizon), Flight().model.A_d, Flight().model.B_d, Flight().model.u_hover) {
    for (; t < 500; ++t) Step();
  }
  void Step() {
    const size_t i = t % kFlightSteps;
    if (i == 0) dlu.ResetHistory();  // the flight restarts: no disturbance across the jump
    dlu.Observe(Flight().states[i], Flight().inputs[i > 0 ? i - 1 : 0]);
    ++t;
  }
  DisturbanceLearningUnit dlu;
  size_t t = 0;
};

LearningControllerConfig ControllerConfig() {
  LearningControllerConfig c;
  c.policy = GaussianMlpConfig::ForInputBox(Flight().model.u_hover, Input(0.0, -0.35, -0.35),
                                            Input(0.556, 0.35, 0.35));
  return c;
}

void BM_DluObserveAndPredict(benchmark::State& state) {
  WarmDlu warm(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    warm.Step();
    benchmark::DoNotOptimize(warm.dlu.PredictBounds());
  }
}
BENCHMARK(BM_DluObserveAndPredict)->Arg(10)->Arg(20);

void BM_PolicyPropose(benchmark::State& state) {
  LearningController c(ControllerConfig());
  size_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.Propose(Flight().states[t % kFlightSteps], State::Zero()));
    ++t;
  }
}
BENCHMARK(BM_PolicyPropose);

void BM_PolicyTrainStep(benchmark::State& state) {
  LearningController c(ControllerConfig());
  const Eigen::Matrix<double, 3, 6> K = testing::TeacherGain();
  std::vector<ActionProposal> proposals;
  for (int i = 0; i < 256; ++i) proposals.push_back(c.Propose(Flight().states[i * 7], State::Zero()));
  size_t t = 0;
  for (auto _ : state) {
    const ActionProposal& p = proposals[t % proposals.size()];
    benchmark::DoNotOptimize(c.Learn(p, Flight().model.u_hover - K * p.error, true));
    ++t;
  }
}
BENCHMARK(BM_PolicyTrainStep);

void BM_LearningControlStep(benchmark::State& state) {
  WarmDlu warm(10);
  LearningController c(ControllerConfig());
  const Eigen::Matrix<double, 3, 6> K = testing::TeacherGain();
  for (auto _ : state) {
    warm.Step();
    benchmark::DoNotOptimize(warm.dlu.PredictBounds());
    const ActionProposal p = c.Propose(Flight().states[warm.t % kFlightSteps], State::Zero());
    benchmark::DoNotOptimize(c.Learn(p, Flight().model.u_hover - K * p.error, true));
  }
}
BENCHMARK(BM_LearningControlStep);

}  // namespace
}  // namespace skyshield::learning
