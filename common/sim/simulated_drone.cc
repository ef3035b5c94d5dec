#include "sim/simulated_drone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/rk4.h"

namespace skyshield::sim {
namespace {

// The footprint within this of the floor touches it.
constexpr double kTouchingM = 1e-9;


estimation::StateEstimator MakeEstimator(const SimConfig& c) {
  c.Validate();
  estimation::StateEstimatorConfig e = c.estimator;
  // The estimator's sample period is the motion capture's.
  e.sample_period_s = c.SubstepS() * c.drone.mocap_period_substeps;
  return estimation::StateEstimator(e, c.quadrotor);
}

}  // namespace

SimulatedDrone::SimulatedDrone(const SimConfig& config, const Eigen::Vector3d& start_position_m,
                               std::uint64_t seed)
    : config_(config),
      field_(config.field, config.world, SplitMix64(seed, 0)),
      model_(dynamics::DiscretizeHoverModel(config.quadrotor, config.control_period_s)),
      noise_(SplitMix64(seed, 1)),
      attitude_noise_(SplitMix64(seed, 2)),
      estimator_(MakeEstimator(config)) {
  if (!start_position_m.allFinite()) {
    throw std::invalid_argument("SimulatedDrone: start_position_m has a non-finite entry");
  }
  const Eigen::Vector3d& half = config_.drone.footprint_half_extents_m;
  rest_z_m_ = config_.world.floor_z_m() + half.z();
  if (start_position_m.z() < rest_z_m_ - 1e-12) {
    throw std::invalid_argument("SimulatedDrone: start altitude " +
                                std::to_string(start_position_m.z()) +
                                " m is below the rest height " + std::to_string(rest_z_m_) + " m");
  }
  const FootprintClearance clearance = config_.world.Clearance(start_position_m, half);
  if (clearance.wall_clearance_m <= 0.0) {
    throw std::invalid_argument("SimulatedDrone: the start footprint touches wall piece " +
                                std::to_string(clearance.nearest_wall));
  }
  s_.head<3>() = start_position_m;
  truth_.state.head<3>() = start_position_m;
  truth_.applied_input = config_.quadrotor.HoverInput();
  truth_.wall_clearance_m = clearance.wall_clearance_m;
  truth_.min_wall_clearance_m = clearance.wall_clearance_m;
  truth_.floor_clearance_m = clearance.floor_clearance_m;
  truth_.on_ground = clearance.floor_clearance_m <= kTouchingM;
  truth_.ground_contact_in_step = truth_.on_ground;
  truth_.confinement = field_.Sample(start_position_m).confinement;
  SampleSensors();
  estimator_.Reset(mocap_position_m_, attitude_sample_rad_);
  Publish(0.0);
}

SimulatedDrone::Vector8 SimulatedDrone::Derivative(const Vector8& s, const dynamics::Input& u,
                                                   Eigen::Vector3d* disturbance) const {
  const Eigen::Vector3d p = s.head<3>();
  const double phi = s(6), theta = s(7);
  const double c_phi = std::cos(phi), s_phi = std::sin(phi);
  const double c_theta = std::cos(theta), s_theta = std::sin(theta);
  // R_y(θ) R_x(φ) e₃ for ψ = 0 (dynamics/nonlinear_model.h).
  const Eigen::Vector3d thrust_direction(c_phi * s_theta, -s_phi, c_phi * c_theta);
  const double f_over_m = u(dynamics::kThrustIndex) / config_.quadrotor.mass_kg;
  const double ground_factor = field_.GroundEffectThrustFactor(p.z() - config_.world.floor_z_m());
  *disturbance = field_.AccelerationMps2(p) + (ground_factor - 1.0) * f_over_m * thrust_direction;
  Vector8 d;
  d.head<3>() = s.segment<3>(3);
  d.segment<3>(3) = f_over_m * thrust_direction + *disturbance;
  d(5) -= config_.quadrotor.gravity_mps2;
  const double tau = config_.drone.attitude_time_constant_s;
  d(6) = (u(dynamics::kRollIndex) - phi) / tau;
  d(7) = (u(dynamics::kPitchIndex) - theta) / tau;
  return d;
}

void SimulatedDrone::SampleSensors() {
  const double sigma = config_.drone.mocap_noise_std_m;
  for (int i = 0; i < 3; ++i) mocap_position_m_(i) = s_(i) + sigma * noise_.Next();
  const double sigma_att = config_.drone.attitude_noise_std_rad;
  for (int i = 0; i < 2; ++i) attitude_sample_rad_(i) = s_(6 + i) + sigma_att * attitude_noise_.Next();
}

void SimulatedDrone::Publish(double time_s) {
  const estimation::StateEstimate& e = estimator_.estimate();
  measurement_.time_s = time_s;
  measurement_.state = e.state;
  measurement_.attitude_rad = e.attitude_rad;
  measurement_.position_std_m = e.position_std_m;
  measurement_.mocap_position_m = mocap_position_m_;
}

Measurement SimulatedDrone::Step(const dynamics::Input& command) {
  if (!command.allFinite()) {
    throw std::invalid_argument("SimulatedDrone::Step: the command has a non-finite entry");
  }
  const dynamics::QuadrotorParams& q = config_.quadrotor;
  const dynamics::Input u = command.cwiseMax(q.InputLower()).cwiseMin(q.InputUpper());
  const dynamics::State x_before = s_.head<6>();
  const Eigen::Vector3d& half = config_.drone.footprint_half_extents_m;
  const int substeps = config_.drone.substeps_per_period;
  const double h = config_.SubstepS();

  Eigen::Vector3d disturbance_integral = Eigen::Vector3d::Zero();
  double step_clearance = std::numeric_limits<double>::infinity();
  truth_.ground_contact_in_step = false;
  for (int k = 1; k <= substeps; ++k) {
    if (!truth_.collided) {
      Eigen::Vector3d stage_disturbance;
      const auto f = [&](const Vector8& s) { return Derivative(s, u, &stage_disturbance); };
      s_ = Rk4Step(f, s_, h, [&](const Vector8&, double weight) {
        disturbance_integral += weight * stage_disturbance;
      });
      // The floor holds the drone; a hard contact is a crash.
      if (s_(2) < rest_z_m_) {
        if (s_(5) < -config_.drone.max_touchdown_speed_mps) {
          truth_.collided = true;
          truth_.collision = CollisionKind::kFloor;
        }
        s_(2) = rest_z_m_;
        s_.segment<3>(3).setZero();
      }
      truth_.on_ground = s_(2) <= rest_z_m_ + kTouchingM;
      truth_.ground_contact_in_step = truth_.ground_contact_in_step || truth_.on_ground;
      const FootprintClearance c = config_.world.Clearance(s_.head<3>(), half);
      step_clearance = std::min(step_clearance, c.wall_clearance_m);
      if (!truth_.collided && c.wall_clearance_m <= 0.0) {
        truth_.collided = true;
        truth_.collision = CollisionKind::kWall;
        truth_.collision_wall = c.nearest_wall;
      }
      if (truth_.collided) s_.segment<3>(3).setZero();
    }
    field_.AdvanceTurbulence(h);
    if (k % config_.drone.mocap_period_substeps == 0) {
      SampleSensors();
      estimator_.Step(u, mocap_position_m_, attitude_sample_rad_);
    }
  }
  ++steps_;
  const double dt = config_.control_period_s;
  const double time_s = static_cast<double>(steps_) * dt;

  truth_.time_s = time_s;
  truth_.state = s_.head<6>();
  truth_.attitude_rad = s_.tail<2>();
  truth_.applied_input = u;
  truth_.disturbance_accel_mps2 = disturbance_integral / dt;
  truth_.model_disturbance =
      dynamics::DisturbanceFromTransition(model_, x_before, u - q.HoverInput(), truth_.state);
  if (std::isfinite(step_clearance)) truth_.wall_clearance_m = step_clearance;
  truth_.min_wall_clearance_m = std::min(truth_.min_wall_clearance_m, truth_.wall_clearance_m);
  truth_.floor_clearance_m = (s_(2) - half.z()) - config_.world.floor_z_m();
  truth_.confinement = field_.Sample(s_.head<3>()).confinement;

  Publish(time_s);
  return measurement_;
}

}  // namespace skyshield::sim
