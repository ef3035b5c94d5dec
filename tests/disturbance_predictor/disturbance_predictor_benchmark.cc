// One control step of the predictor core: state(k) → Observe (disturbance, training of 3 × 2 SGD regressors on
// (9N + 8) features) → bounds(k), at the default horizon N = 10 once learned bounds flow, and in restrictive mode.
#include <random>

#include <benchmark/benchmark.h>

#include "disturbance_predictor/disturbance_predictor_core.h"

namespace skyshield::disturbance_predictor {
namespace {

void Step(benchmark::State& bench, bool restrictive) {
  DisturbancePredictorConfig config;
  config.dlu.restrictive = restrictive;
  DisturbancePredictorCore core(config);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.005);
  loop::StateSample state;
  state.drone_id = "cf1";
  state.applied = config.quadrotor.HoverInput();
  state.applied_source = loop::CommandSource::kPolicy;
  uint64_t k = 0;
  auto next = [&] {
    state.sim_time_s = 0.02 * static_cast<double>(k);
    state.seq = k++;
    state.x << noise(rng), noise(rng), 1.0 + noise(rng), noise(rng), noise(rng), noise(rng);
    return core.OnState(state);
  };
  for (int i = 0; i < 200; ++i) next();  // past warm-up
  for (auto _ : bench) benchmark::DoNotOptimize(next());
  bench.counters["learned_share"] =
      static_cast<double>(core.counters().learned) / static_cast<double>(core.counters().bounds);
}

void BM_PredictorStepLearned(benchmark::State& bench) { Step(bench, false); }
void BM_PredictorStepRestrictive(benchmark::State& bench) { Step(bench, true); }
BENCHMARK(BM_PredictorStepLearned);
BENCHMARK(BM_PredictorStepRestrictive);

}  // namespace
}  // namespace skyshield::disturbance_predictor
