// Hot paths of the shield (DESIGN.md, "Exactness and speed"): ~100 containment tests per decision on 6-D sets
// that decompose into three 2-D blocks, obstacle tests of boxes against prisms, and order reduction.
//
// Run: build-*/tests/zonotope/zonotope_benchmark (figures in the README come from a Release build).

#include <random>

#include <benchmark/benchmark.h>

#include "test_util.h"
#include "zonotope/containment.h"
#include "zonotope/disjointness.h"
#include "zonotope/order_reduction.h"

namespace skyshield::zonotope {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A 6-D set with `per_block` random generators in each of the 2-D blocks {0,1}, {2,3}, {4,5}.
Zonotope BlockSet(std::mt19937& rng, int per_block, double c_scale, double g_scale) {
  MatrixXd G = MatrixXd::Zero(6, 3 * per_block);
  for (int b = 0; b < 3; ++b) {
    G.block(2 * b, b * per_block, 2, per_block) = testing::RandomMatrix(rng, 2, per_block, g_scale);
  }
  return Zonotope(testing::RandomVector(rng, 6, c_scale), G);
}

// The inner sets: 60 generators (20 per block), small; the outer sets: 21 generators (7 per block), large.
struct ShieldLikePair {
  Zonotope inner;
  Zonotope outer;
};

ShieldLikePair MakePair(bool contained) {
  std::mt19937 rng(1);
  Zonotope outer = BlockSet(rng, 7, 0.0, 1.0);
  Zonotope inner = BlockSet(rng, 20, 0.0, 0.02);
  if (!contained) {
    // Push the last block out so the whole test runs before it fails.
    VectorXd t = VectorXd::Zero(6);
    t[4] = 100.0;
    inner = inner.Translate(t);
  }
  if (IsSubset(inner, outer).contained != contained) std::abort();
  return {inner, outer};
}

void BM_IsSubsetAuto6D_Contained(benchmark::State& state) {
  const ShieldLikePair p = MakePair(true);
  for (auto _ : state) benchmark::DoNotOptimize(IsSubset(p.inner, p.outer).contained);
}
BENCHMARK(BM_IsSubsetAuto6D_Contained);

void BM_IsSubsetAuto6D_NotContainedLastBlock(benchmark::State& state) {
  const ShieldLikePair p = MakePair(false);
  for (auto _ : state) benchmark::DoNotOptimize(IsSubset(p.inner, p.outer).contained);
}
BENCHMARK(BM_IsSubsetAuto6D_NotContainedLastBlock);

void BM_DecoupledBlocks6D(benchmark::State& state) {
  const ShieldLikePair p = MakePair(true);
  for (auto _ : state) benchmark::DoNotOptimize(DecoupledBlocks(p.inner, p.outer).size());
}
BENCHMARK(BM_DecoupledBlocks6D);

void BM_IsSubset2D(benchmark::State& state) {
  const ShieldLikePair p = MakePair(true);
  const Eigen::Matrix2Xd Gi = p.inner.generators().block(0, 0, 2, 20);
  const Eigen::Matrix2Xd Go = p.outer.generators().block(0, 0, 2, 7);
  const Eigen::Vector2d ci = p.inner.center().head<2>();
  const Eigen::Vector2d co = p.outer.center().head<2>();
  for (auto _ : state) benchmark::DoNotOptimize(IsSubset2D(ci, Gi, co, Go).contained);
}
BENCHMARK(BM_IsSubset2D);

void BM_IsSubset2D_NotContained(benchmark::State& state) {
  const ShieldLikePair p = MakePair(true);
  const Eigen::Matrix2Xd Gi = p.inner.generators().block(0, 0, 2, 20);
  const Eigen::Matrix2Xd Go = p.outer.generators().block(0, 0, 2, 7);
  const Eigen::Vector2d ci = p.inner.center().head<2>() + Eigen::Vector2d(100.0, 0.0);
  const Eigen::Vector2d co = p.outer.center().head<2>();
  for (auto _ : state) benchmark::DoNotOptimize(IsSubset2D(ci, Gi, co, Go).contained);
}
BENCHMARK(BM_IsSubset2D_NotContained);

// The LP path: coupled (dense) 6-D sets, inner with state.range(0) generators, outer with state.range(1).
void BM_IsSubsetLp6DCoupled(benchmark::State& state) {
  std::mt19937 rng(2);
  const Zonotope outer = testing::RandomZonotope(rng, 6, static_cast<int>(state.range(1)), 0.0, 1.0);
  const Zonotope inner =
      testing::RandomZonotope(rng, 6, static_cast<int>(state.range(0)), 0.0, 0.3 / state.range(0));
  bool contained = false;
  for (auto _ : state) {
    contained = IsSubset(inner, outer).contained;
    benchmark::DoNotOptimize(contained);
  }
  state.counters["contained"] = contained ? 1 : 0;
}
BENCHMARK(BM_IsSubsetLp6DCoupled)->Args({10, 12})->Args({20, 20})->Args({60, 20})->Unit(benchmark::kMicrosecond);

void BM_IsSubsetHalfspace3D(benchmark::State& state) {
  std::mt19937 rng(3);
  const Zonotope outer = testing::RandomZonotope(rng, 3, 10, 0.0, 1.0);
  const Zonotope inner = testing::RandomZonotope(rng, 3, 20, 0.0, 0.02);
  for (auto _ : state) {
    benchmark::DoNotOptimize(IsSubset(inner, outer, ContainmentAlgorithm::kHalfspace).contained);
  }
}
BENCHMARK(BM_IsSubsetHalfspace3D)->Unit(benchmark::kMicrosecond);

void BM_ReduceOrderGirard(benchmark::State& state) {
  std::mt19937 rng(4);
  const Zonotope z = testing::RandomZonotope(rng, 6, 60, 0.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(ReduceOrderGirard(z, 3.0).num_generators());
}
BENCHMARK(BM_ReduceOrderGirard);

ConvexPrism Hexagon() {
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < 6; ++i) v.emplace_back(5.0 + std::cos(i * M_PI / 3.0), 2.0 + std::sin(i * M_PI / 3.0));
  return ConvexPrism(v, 0.0, 3.0);
}

void BM_AreDisjointBoxPrism_Disjoint(benchmark::State& state) {
  const ConvexPrism prism = Hexagon();
  // Separated only by a polygon edge normal (passes the bounding-box axes).
  const Box box(Eigen::Vector3d(5.8, 2.8, 1.0), Eigen::Vector3d(6.5, 3.5, 2.0));
  if (!AreDisjoint(box, prism).disjoint) std::abort();
  for (auto _ : state) benchmark::DoNotOptimize(AreDisjoint(box, prism).disjoint);
}
BENCHMARK(BM_AreDisjointBoxPrism_Disjoint);

void BM_AreDisjointBoxPrism_Overlapping(benchmark::State& state) {
  const ConvexPrism prism = Hexagon();
  const Box box(Eigen::Vector3d(5.5, 2.5, 1.0), Eigen::Vector3d(6.5, 3.5, 2.0));
  if (AreDisjoint(box, prism).disjoint) std::abort();
  for (auto _ : state) benchmark::DoNotOptimize(AreDisjoint(box, prism).disjoint);
}
BENCHMARK(BM_AreDisjointBoxPrism_Overlapping);

void BM_AreDisjointZonotopePrism(benchmark::State& state) {
  std::mt19937 rng(5);
  const ConvexPrism prism = Hexagon();
  const Zonotope z = testing::RandomZonotope(rng, 3, static_cast<int>(state.range(0)), 0.5, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(AreDisjoint(z, prism).disjoint);
}
BENCHMARK(BM_AreDisjointZonotopePrism)->Arg(6)->Arg(20);

}  // namespace
}  // namespace skyshield::zonotope
