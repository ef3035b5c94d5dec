// Speed of the simulated drone (DESIGN §6): simulated seconds per wall-clock second (UseRealTime),
// for one drone in-process; the target is >= 1000× real time. Run:
//   build/tests/sim/sim_benchmark --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>

#include "config/scenario_loader.h"
#include "control/lqr_backup_controller.h"
#include "sim/closed_loop_flight.h"
#include "sim/simulated_drone.h"

namespace skyshield::sim {
namespace {

const std::string kScenarios = std::string(SKYSHIELD_SOURCE_DIR) + "/deploy/scenarios/";

// One control step (10 RK4 substeps with the field, collisions, mocap and the α-β tracker) in the
// narrow part of the canyon, under the LQR holding the drone there.
void BM_SimulatedDroneStepInTheNarrowPart(benchmark::State& state) {
  const config::Scenario s = config::LoadScenarioFile(kScenarios + "canyon.textproto");
  const control::LqrBackupController lqr(
      dynamics::DiscretizeHoverModel(s.quadrotor, s.control_period_s), s.quadrotor, s.lqr);
  SimulatedDrone drone(s.sim, Eigen::Vector3d(0.0, 1.5, 0.5), 1);
  dynamics::State goal = dynamics::State::Zero();
  goal.head<3>() = Eigen::Vector3d(0.0, 1.5, 0.5);
  for (auto _ : state) {
    const Measurement m = drone.Step(lqr.Command(drone.measurement().state, goal));
    benchmark::DoNotOptimize(m);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      s.control_period_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedDroneStepInTheNarrowPart)->UseRealTime();

// A whole LQR flight through a scenario (plan, controller, drone, statistics and envelope check).
void BM_FlyWithLqr(benchmark::State& state, const char* file) {
  const config::Scenario s = config::LoadScenarioFile(kScenarios + file);
  const FlightSetup setup = s.MakeFlightSetup();
  double simulated_s = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const FlightSummary summary = FlyWithLqr(setup, seed++);
    simulated_s += summary.duration_s;
    benchmark::DoNotOptimize(summary);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_FlyWithLqr, canyon_small, "canyon_small.textproto")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FlyWithLqr, canyon, "canyon.textproto")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The field's deterministic part at one point (done at each of the 4 RK4 stages of every substep).
void BM_FieldSample(benchmark::State& state) {
  const config::Scenario s = config::LoadScenarioFile(kScenarios + "canyon.textproto");
  const DisturbanceField field(s.sim.field, s.sim.world, 1);
  const Eigen::Vector3d p(0.01, 1.45, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(field.Sample(p));
}
BENCHMARK(BM_FieldSample);

// Footprint clearance to the six wall pieces and the floor (once per substep).
void BM_FootprintClearance(benchmark::State& state) {
  const config::Scenario s = config::LoadScenarioFile(kScenarios + "canyon.textproto");
  const Eigen::Vector3d p(0.01, 1.45, 0.5);
  for (auto _ : state)
    benchmark::DoNotOptimize(s.sim.world.Clearance(p, s.sim.drone.footprint_half_extents_m));
}
BENCHMARK(BM_FootprintClearance);

}  // namespace
}  // namespace skyshield::sim
