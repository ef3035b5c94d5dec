// The tools' per-sample costs: recording codec (CDR ↔ loop sample) and the replay of one verifier step:
//   build/tests/skyshield/skyshield_tools_benchmark
#include <benchmark/benchmark.h>

#include "dds/recording_codec.h"
#include "safety_verifier/recording_replay.h"
#include "skyshield/top_model.h"
#include "synthetic_run.h"

namespace skyshield::cli {
namespace {

loop::StateSample AState() {
  loop::StateSample s;
  s.drone_id = "cf1";
  s.seq = 1234;
  s.stamp_ns = 1700000000000000000;
  s.x << 0.1, 1.2, 0.5, 0.0, 0.1, 0.0;
  return s;
}

void BM_EncodeStateSample(benchmark::State& state) {
  const loop::LoopSample sample = AState();
  for (auto _ : state) benchmark::DoNotOptimize(dds::EncodeRecordedSample(sample, 1));
}
BENCHMARK(BM_EncodeStateSample);

void BM_DecodeStateSample(benchmark::State& state) {
  const recording::proto::RecordedSample recorded = dds::EncodeRecordedSample(AState(), 1);
  std::string error;
  for (auto _ : state) benchmark::DoNotOptimize(dds::DecodeRecordedSample(recorded, &error));
}
BENCHMARK(BM_DecodeStateSample);

// Per replayed step of the synthetic canyon run (60 steps, every verdict kind).
void BM_ReplayStep(benchmark::State& state) {
  const synthetic::SyntheticRun run = synthetic::MakeSyntheticRun(SKYSHIELD_SOURCE_DIR);
  const auto config = safety_verifier::BuildSafetyVerifierConfig(run.scenario, "cf1");
  for (auto _ : state) benchmark::DoNotOptimize(safety_verifier::ReplaySafetyVerifier(config, run.recorded));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(run.steps));
}
BENCHMARK(BM_ReplayStep);

void BM_TopModelAdd(benchmark::State& state) {
  TopModel model(0);
  loop::LoopSample sample = AState();
  int64_t t = 1;
  for (auto _ : state) {
    model.Add(sample, ++t);
    if (t % 100000 == 0) benchmark::DoNotOptimize(model.TakeSnapshot(t));
  }
}
BENCHMARK(BM_TopModelAdd);

}  // namespace
}  // namespace skyshield::cli
