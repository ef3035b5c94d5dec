#include <benchmark/benchmark.h>

#include "control/discrete_algebraic_riccati_equation.h"
#include "control/lqr_backup_controller.h"
#include "dynamics/linear_model.h"

namespace skyshield::control {
namespace {

void BM_DareDroneModel(benchmark::State& state) {
  const dynamics::QuadrotorParams p;
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, 0.02);
  const LqrWeights w = LqrWeights::Default(p);
  const Eigen::MatrixXd Q = w.q_diag.asDiagonal();
  const Eigen::MatrixXd R = w.r_diag.asDiagonal();
  for (auto _ : state) {
    benchmark::DoNotOptimize(DiscreteAlgebraicRiccatiEquation(d.A_d, d.B_d, Q, R));
  }
}
BENCHMARK(BM_DareDroneModel);

void BM_BackupControllerConstruction(benchmark::State& state) {
  const dynamics::QuadrotorParams p;
  const dynamics::DiscreteLinearModel d = dynamics::DiscretizeHoverModel(p, 0.02);
  const LqrWeights w = LqrWeights::Default(p);
  for (auto _ : state) {
    LqrBackupController c(d, p, w);
    benchmark::DoNotOptimize(c.gain().data());
  }
}
BENCHMARK(BM_BackupControllerConstruction);

void BM_BackupControllerCommand(benchmark::State& state) {
  const dynamics::QuadrotorParams p;
  const LqrBackupController c(dynamics::DiscretizeHoverModel(p, 0.02), p, LqrWeights::Default(p));
  dynamics::State x;
  x << 0.1, -0.2, 0.05, 0.3, 0.0, -0.1;
  const dynamics::State goal = dynamics::State::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(c.Command(x, goal));
  }
}
BENCHMARK(BM_BackupControllerCommand);

void BM_DiscretizeZeroOrderHoldDrone(benchmark::State& state) {
  const dynamics::ContinuousLinearModel m = dynamics::LinearizeAtHover({});
  for (auto _ : state) {
    benchmark::DoNotOptimize(dynamics::DiscretizeZeroOrderHold(m, 0.02));
  }
}
BENCHMARK(BM_DiscretizeZeroOrderHoldDrone);

}  // namespace
}  // namespace skyshield::control
