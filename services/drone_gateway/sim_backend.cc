#include "sim_backend.h"

#include <algorithm>
#include <cmath>

namespace skyshield::drone_gateway {

SimBackend::SimBackend(const sim::SimConfig& config, const Eigen::Vector3d& start_position_m, std::uint64_t seed)
    : drone_(config, start_position_m, seed) {}

loop::StateSample SimBackend::Measure() const {
  const sim::Measurement& m = drone_.measurement();
  loop::StateSample s;
  s.x = m.state;
  s.attitude_rad = Eigen::Vector3d(m.attitude_rad(0), m.attitude_rad(1), 0.0);
  s.position_std_m = m.position_std_m;
  s.sim_time_s = m.time_s;
  s.source = loop::StateSource::kSim;
  return s;
}

dynamics::Input SimBackend::Apply(const dynamics::Input& u) {
  drone_.Step(u);
  return drone_.truth().applied_input;
}

std::optional<loop::TruthSample> SimBackend::Truth() const {
  const sim::Truth& t = drone_.truth();
  loop::TruthSample s;
  s.true_position_m = t.state.head<3>();
  s.true_velocity_mps = t.state.tail<3>();
  s.disturbance_accel_mps2 = t.disturbance_accel_mps2;
  s.collided = t.collided;
  // This step's smallest footprint-to-wall clearance; without walls "far" (the topic carries finite numbers).
  constexpr double kFarM = 1000.0;
  s.min_clearance_m = std::isfinite(t.wall_clearance_m) ? std::min(t.wall_clearance_m, kFarM) : kFarM;
  return s;
}

}  // namespace skyshield::drone_gateway
