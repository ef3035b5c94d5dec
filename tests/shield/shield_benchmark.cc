// Shield hot paths at N = 10 on the 6-D drone (README "Performance"):
//   build/tests/shield/shield_benchmark
#include <benchmark/benchmark.h>

#include "dynamics/prediction_model.h"
#include "shield/feedback_recoverable_sets.h"
#include "shield/reachability_shield.h"
#include "shield/reachable_sets.h"
#include "shield_test_support.h"
#include "zonotope/containment.h"

namespace skyshield::shield {
namespace {

using testing::DroneModel;
using testing::DroneShieldParams;
using testing::SymmetricW;
using zonotope::Box;

Eigen::VectorXd State(double y, double vy) {
  Eigen::VectorXd x(6);
  x << 0.0, y, 1.0, 0.0, vy, 0.0;
  return x;
}

ShieldParams CanyonLikeParams() {
  ShieldParams params = DroneShieldParams();
  params.obstacles.push_back(zonotope::ConvexPrism({{-1.0, 1.0}, {-0.3, 1.0}, {-0.15, 1.7}, {-1.0, 1.7}}, 0.0, 2.0));
  params.obstacles.push_back(zonotope::ConvexPrism({{0.3, 1.0}, {1.0, 1.0}, {1.0, 1.7}, {0.15, 1.7}}, 0.0, 2.0));
  return params;
}

// The canyon walls with the feedback recoverability sets P_j (ShieldParams::recovery_sets).
ShieldParams FeedbackCanyonLikeParams() {
  ShieldParams params = CanyonLikeParams();
  params.recovery_sets = RecoverySets::kFeedback;
  return params;
}

void BM_ForwardReachableSets6D(benchmark::State& state) {
  const auto model = DroneModel();
  const Box W = SymmetricW(0.0005, 0.005);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ForwardReachableSetsHeldInput(model.A_d, model.B_d, State(0.5, 0.1), Eigen::Vector3d::Zero(), W, 10));
  }
}
BENCHMARK(BM_ForwardReachableSets6D);

void BM_InnerRecoverableSets6D(benchmark::State& state) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  const Box W = SymmetricW(0.0005, 0.005);
  const Eigen::VectorXd x = State(0.5, 0.1);
  const Box T(x.array() - 0.1, x.array() + 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(InnerRecoverableSets(model.A_d, model.B_d, T, U, W, 10));
}
BENCHMARK(BM_InnerRecoverableSets6D);

void BM_Containment6DBlocksAuto(benchmark::State& state) {
  const dynamics::QuadrotorParams p;
  const auto model = DroneModel(p);
  const Box U(p.DeviationInputLower(), p.DeviationInputUpper());
  const Box W = SymmetricW(0.0005, 0.005);
  const Eigen::VectorXd x = State(0.5, 0.0);
  const auto Z = ForwardReachableSetsHeldInput(model.A_d, model.B_d, x, Eigen::Vector3d::Zero(), W, 10);
  const Box T(x.array() - 0.1, x.array() + 0.1);
  const auto Omega = InnerRecoverableSets(model.A_d, model.B_d, T, U, W, 10);
  for (auto _ : state) benchmark::DoNotOptimize(zonotope::IsSubset(Z[10], *Omega[10]));
}
BENCHMARK(BM_Containment6DBlocksAuto);

// The whole decision φ(x, u) at N = 10 with two canyon walls: a safe hover (the full check runs), and an
// unsafe full tilt (early exit), with either recoverability construction. `alternate_W` alternates two W boxes,
// so that every call of the feedback shield rebuilds its shapes (the learned mode, where the DLU's box changes
// every step); with a fixed W they are built once and only translated.
// `alternate_x` alternates two states (y = 1.2 and 0.3 m, whose boxes [y − h, y + h] have radii differing in the last bit)
// with W fixed, as in flight (the restrictive and fixed-box modes): the
// feedback shapes must then not be rebuilt.
void BM_ShieldDecisionSafe(benchmark::State& state, const ShieldParams& params, bool alternate_W, bool alternate_x) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box W[2] = {SymmetricW(0.0005, 0.005), SymmetricW(0.0005, alternate_W ? 0.0051 : 0.005)};
  const Eigen::VectorXd x[2] = {State(1.2, 0.0), State(alternate_x ? 0.3 : 1.2, 0.0)};
  if (!shield.Evaluate(x[1], Eigen::Vector3d::Zero(), W[1]).safe) state.SkipWithError("expected a safe case");
  int i = 0;
  for (auto _ : state) {
    i ^= 1;
    benchmark::DoNotOptimize(shield.Evaluate(x[i], Eigen::Vector3d::Zero(), W[i]));
  }
}
BENCHMARK_CAPTURE(BM_ShieldDecisionSafe, OpenLoop, CanyonLikeParams(), false, false);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafe, Feedback, FeedbackCanyonLikeParams(), false, false);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafe, FeedbackStateChanges, FeedbackCanyonLikeParams(), false, true);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafe, OpenLoopWChanges, CanyonLikeParams(), true, false);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafe, FeedbackWChanges, FeedbackCanyonLikeParams(), true, false);

// The same decision on the attitude-lag model (dynamics::PlantModelKind::kAttitudeLag, 8-D: blocks [x, v_x, θ],
// [y, v_y, φ], [z, v_z]), τ = 0.05 s. feedback_max_block_states = 2: the 3-D blocks use Ω_j, z uses P_j; 3: every
// block P_j (the 3-D shapes are built once: W fixed).
void BM_ShieldDecisionSafeLag(benchmark::State& state, int feedback_max_block_states, bool alternate_W) {
  dynamics::PredictionModelConfig lag;
  lag.kind = dynamics::PlantModelKind::kAttitudeLag;
  lag.attitude_time_constant_s = 0.05;
  const dynamics::PredictionModel model(lag, dynamics::QuadrotorParams{}, 0.02);
  ShieldParams params = FeedbackCanyonLikeParams();
  params.target_half_widths = model.TargetHalfWidths(params.target_half_widths);
  params.feedback_max_block_states = feedback_max_block_states;
  const ReachabilityShield shield(model.discrete().A_d, model.discrete().B_d, params);
  Box W[2] = {SymmetricW(0.0005, 0.005), SymmetricW(0.0005, alternate_W ? 0.0051 : 0.005)};
  for (Box& w : W) {
    Eigen::VectorXd lower, upper;
    model.ExtendDisturbanceBox(w.lower(), w.upper(), &lower, &upper);
    w = Box(lower, upper);
  }
  const Eigen::VectorXd x = model.StateOf(dynamics::State(State(1.2, 0.0)), Eigen::Vector3d::Zero());
  if (!shield.Evaluate(x, Eigen::Vector3d::Zero(), W[1]).safe) state.SkipWithError("expected a safe case");
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(shield.Evaluate(x, Eigen::Vector3d::Zero(), W[i ^= 1]));
}
BENCHMARK_CAPTURE(BM_ShieldDecisionSafeLag, OpenLoop3D, 2, false);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafeLag, OpenLoop3DWChanges, 2, true);
BENCHMARK_CAPTURE(BM_ShieldDecisionSafeLag, Feedback3D, 3, false);
// (With W changing every call, feedback on the 3-D blocks rebuilds two sets of BM_FeedbackSets3DLagAxis per
// decision: about 2 × that figure. Not registered, to keep the benchmark's ctest run short.)

// P_0..P_10 of one 3-D block [p, v, θ] with a first-order attitude lag (facet clipping, DESIGN §3's 9-D model).
void BM_FeedbackSets3DLagAxis(benchmark::State& state) {
  constexpr double dt = 0.02, g = 9.81, tau = 0.1;
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 1) = dt;
  A(1, 2) = g * dt;
  A(2, 2) = 1.0 - dt / tau;
  const Eigen::Vector3d B(0.0, 0.0, dt / tau);
  const Box U(Eigen::VectorXd::Constant(1, -0.35), Eigen::VectorXd::Constant(1, 0.35));
  const FeedbackRecoverableSetBuilder builder(A, B, U, 10);
  auto shapes = builder.AllocateShapes();
  const Eigen::Vector3d T_radius(0.075, 0.1, 0.05);
  Eigen::Vector3d W_radius(0.0005, 0.005, 0.002);
  int rows = 0;
  for (auto _ : state) {
    W_radius(1) = W_radius(1) == 0.005 ? 0.0051 : 0.005;  // force a rebuild
    builder.BuildShapes(T_radius, W_radius, shapes);
    rows = shapes.num_rows.back();
  }
  state.counters["rows_P10"] = rows;
}
BENCHMARK(BM_FeedbackSets3DLagAxis)->Unit(benchmark::kMillisecond);

void BM_ShieldDecisionUnsafe(benchmark::State& state, const ShieldParams& params) {
  const auto model = DroneModel();
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box W = SymmetricW(0.0005, 0.005);
  const Eigen::VectorXd x = State(1.2, 0.0);
  const Eigen::Vector3d tilt(0.0, 0.0, 0.3);
  if (shield.Evaluate(x, tilt, W).safe) state.SkipWithError("expected an unsafe case");
  for (auto _ : state) benchmark::DoNotOptimize(shield.Evaluate(x, tilt, W));
}
BENCHMARK_CAPTURE(BM_ShieldDecisionUnsafe, OpenLoop, CanyonLikeParams());
BENCHMARK_CAPTURE(BM_ShieldDecisionUnsafe, Feedback, FeedbackCanyonLikeParams());

// The general path: the drone model with weak cross-axis coupling (one 6-D block), decided with the
// Sadraddini–Tedrake LP.
void BM_ShieldDecisionCoupledLp(benchmark::State& state) {
  auto model = DroneModel();
  model.A_d(3, 4) = 1e-3;
  model.A_d(4, 5) = 1e-3;
  model.A_d(5, 3) = 1e-3;
  ShieldParams params = DroneShieldParams();
  params.horizon_steps = static_cast<int>(state.range(0));
  const ReachabilityShield shield(model.A_d, model.B_d, params);
  const Box W = SymmetricW(0.0005, 0.005);
  const Eigen::VectorXd x = State(0.5, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(shield.Evaluate(x, Eigen::Vector3d::Zero(), W));
  state.counters["blocks"] = static_cast<double>(shield.blocks().size());
}
BENCHMARK(BM_ShieldDecisionCoupledLp)->Arg(3)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace skyshield::shield
