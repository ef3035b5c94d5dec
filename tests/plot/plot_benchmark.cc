#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "plot/figure.h"
#include "plot/ticks.h"

namespace skyshield::plot {
namespace {

void BM_NiceTicks(benchmark::State& state) {
  double lo = -3.7;
  for (auto _ : state) {
    benchmark::DoNotOptimize(NiceTicks(lo, 1234.5, 8));
    lo += 1e-9;
  }
}
BENCHMARK(BM_NiceTicks);

/// A 1600 × 900 figure, two panels, each with `series` lines of state.range(0) points (time series).
Figure LineFigure(int points, int series) {
  Figure fig(1600, 900, 2, 1);
  for (int panel = 0; panel < 2; ++panel) {
    Axes& ax = fig.At(panel, 0);
    for (int s = 0; s < series; ++s) {
      std::vector<double> x(points), y(points);
      for (int i = 0; i < points; ++i) {
        x[i] = i * 0.01;
        y[i] = std::sin(i * 0.002 * (s + 1)) + 0.05 * std::sin(i * 1.3 + s);
      }
      ax.Line(x, y, LineStyle{Palette(s), 1.0, {}}, "series");
    }
    ax.SetLegend(true);
  }
  return fig;
}

void BM_EncodePngLines(benchmark::State& state) {
  const Figure fig = LineFigure(static_cast<int>(state.range(0)), 3);
  std::size_t bytes = 0;
  for (auto _ : state) bytes = fig.EncodePng().size();
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePngLines)->Arg(15000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_EncodeSvgLines(benchmark::State& state) {
  const Figure fig = LineFigure(static_cast<int>(state.range(0)), 3);
  std::size_t bytes = 0;
  for (auto _ : state) bytes = fig.EncodeSvg().size();
  state.counters["svg_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeSvgLines)->Arg(15000)->Unit(benchmark::kMillisecond);

void BM_EncodePngHeatmap(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Figure fig(1200, 900);
  HeatGrid g = HeatGrid::Empty(0, 0, 1, 1, n, n);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) g.at(ix, iy) = (ix * 7 + iy * 13) % 17 == 0 ? NAN : std::sin(0.1 * ix) * std::cos(0.1 * iy);
  }
  fig.At(0, 0).Heatmap(g, -1, 1, Color{0.85, 0.85, 0.85, 1}, "value");
  fig.At(0, 0).SetEqualAspect(true);
  std::size_t bytes = 0;
  for (auto _ : state) bytes = fig.EncodePng().size();
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePngHeatmap)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace skyshield::plot
