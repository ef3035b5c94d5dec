// Recording throughput (skyshield record writes one record per DDS sample; a lockstep flight produces ~6000
// samples per second of wall time):
//   build/tests/recording/recording_benchmark
#include <unistd.h>

#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

#include "recording/recording_format.h"
#include "recording/recording_reader.h"
#include "recording/recording_writer.h"

namespace skyshield::recording {
namespace {

// About the size of a `state` sample's CDR (~130 bytes).
proto::RecordedSample StateLikeSample(int64_t t) {
  return MakeRecordedSample("state", "skyshield::msg::State", t, std::string(132, '\x5A'));
}

std::string BenchmarkPath() { return "/tmp/skyshield_recording_benchmark_" + std::to_string(::getpid()) + ".rec"; }

void BM_AppendSample(benchmark::State& state) {
  const std::string path = BenchmarkPath();
  RecordingWriter writer(path, proto::RecordingHeader());
  int64_t t = 0;
  for (auto _ : state) writer.Append(StateLikeSample(++t));
  writer.Close();
  state.SetItemsProcessed(state.iterations());
  std::remove(path.c_str());
}
BENCHMARK(BM_AppendSample);

void BM_ReadSamples(benchmark::State& state) {
  const std::string path = BenchmarkPath();
  {
    RecordingWriter writer(path, proto::RecordingHeader());
    for (int64_t t = 0; t < 10000; ++t) writer.Append(StateLikeSample(t));
  }
  for (auto _ : state) {
    RecordingReader reader(path);
    while (auto sample = reader.Next()) benchmark::DoNotOptimize(sample->cdr().size());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadSamples);

}  // namespace
}  // namespace skyshield::recording
