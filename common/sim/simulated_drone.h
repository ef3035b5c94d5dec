#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"
#include "estimation/state_estimator.h"
#include "sim/disturbance_field.h"
#include "sim/random_source.h"
#include "sim/sim_config.h"

// The simulated Crazyflie of the mock gateway (DESIGN §6), driven one control period at a time.

namespace skyshield::sim {

/// What the gateway knows: its state estimate (estimation::StateEstimator) after the step's last sensor sample.
struct Measurement {
  double time_s = 0.0;
  /// [p̂; v̂], m and m/s: the Kalman filter's estimate, or for the α-β kind the latest motion-capture sample and
  /// the tracker's velocity.
  dynamics::State state = dynamics::State::Zero();
  /// Roll and pitch of the estimate, rad.
  Eigen::Vector2d attitude_rad = Eigen::Vector2d::Zero();
  /// Standard deviation of the position estimate's error per axis, m.
  Eigen::Vector3d position_std_m = Eigen::Vector3d::Zero();
  /// The latest motion-capture sample (true position + N(0, σ_n² I)), m.
  Eigen::Vector3d mocap_position_m = Eigen::Vector3d::Zero();
};

enum class CollisionKind { kNone, kWall, kFloor };

/// What only the simulation knows (never given to the shield; DESIGN §2 `truth` topic).
struct Truth {
  double time_s = 0.0;
  /// True [p; v] (m, m/s) and attitude (roll, pitch; rad).
  dynamics::State state = dynamics::State::Zero();
  Eigen::Vector2d attitude_rad = Eigen::Vector2d::Zero();
  /// The command as applied over the last step, after saturation into U.
  dynamics::Input applied_input = dynamics::Input::Zero();
  /// Mean over the last step of the air's acceleration: field a(p, t) plus the ground effect's
  /// extra thrust (GE − 1) f_T/m R e₃, m/s².
  Eigen::Vector3d disturbance_accel_mps2 = Eigen::Vector3d::Zero();
  /// w_t = x_{t+1} − (A_d x_t + B_d δu_t) on the TRUE states (paper §III-B): everything the linear
  /// model misses (air, attitude lag, nonlinearity, saturation), without sensor noise.
  dynamics::State model_disturbance = dynamics::State::Zero();
  /// Field confinement c(p) at the end of the step (DisturbanceField::Sample).
  double confinement = 0.0;
  bool collided = false;
  CollisionKind collision = CollisionKind::kNone;
  /// The wall piece hit (index into World::walls()), −1 otherwise.
  int collision_wall = -1;
  /// Smallest footprint-to-wall clearance over the last step's substeps, m (+∞ without walls).
  double wall_clearance_m = 0.0;
  /// Smallest wall clearance since the start, m.
  double min_wall_clearance_m = 0.0;
  /// Height of the footprint's bottom above the floor at the end of the step, m.
  double floor_clearance_m = 0.0;
  /// The footprint touches the floor at the end of the step (within 1 nm; the floor holds the
  /// drone: z clamped at the rest height, velocity zeroed when it would sink).
  bool on_ground = false;
  /// The footprint touched the floor after some substep of the last step (the linear model does not
  /// describe such a step).
  bool ground_contact_in_step = false;
};

/// The Crazyflie under its onboard attitude loop, in the world's disturbance field.
///
/// State s = [p; v; φ; θ] ∈ R⁸ (yaw held at 0), input u = [f_T, φ_c, θ_c] held over each control
/// period after saturation into U (thrust into [thrust_min, thrust_max], tilt into ±max_tilt):
///   ṗ = v
///   v̇ = (GE(z) f_T / m) [cos φ sin θ, −sin φ, cos φ cos θ]ᵀ − g e₃ + a(p, t)     (paper eq. 15)
///   φ̇ = (φ_c − φ)/τ,  θ̇ = (θ_c − θ)/τ                                          (attitude lag)
/// integrated with RK4 (rk4.h) at control_period_s / substeps_per_period, the turbulence advanced
/// between substeps (DisturbanceField), GE the ground effect. After each substep: the floor holds
/// the drone (z ≥ floor + h_z; a contact faster than max_touchdown_speed_mps is a crash) and the
/// footprint box is tested against every wall (clearance ≤ 0 is a collision). A collided drone
/// stays where it hit, motionless. Every mocap_period_substeps substeps the position is sampled
/// with noise N(0, σ_n²) and the roll and pitch with noise N(0, σ_att²) (the onboard attitude estimate), and
/// both are fed with the applied input to the gateway's estimator (estimation::StateEstimator, configured by
/// SimConfig::estimator; its sample period is the motion capture's). The floor's push is not in the
/// estimator's model: its air state absorbs it while the drone rests, and sheds it within about τ_a of take-off.
///
/// Deterministic per seed: the turbulence, the position noise and the attitude noise draw from three streams
/// seeded with SplitMix64(seed, 0), SplitMix64(seed, 1) and SplitMix64(seed, 2).
class SimulatedDrone {
 public:
  /// Starts at rest at start_position_m with zero attitude.
  /// @throws std::invalid_argument if config is invalid (SimConfig::Validate).
  /// @throws std::invalid_argument if start_position_m is non-finite, below the floor rest height
  ///         floor_z + h_z, or its footprint touches a wall.
  SimulatedDrone(const SimConfig& config, const Eigen::Vector3d& start_position_m,
                 std::uint64_t seed);

  /// Advances one control period with the command held.
  /// @param command [f_T (N), φ_c (rad), θ_c (rad)]; saturated into U.
  /// @return the measurement at the end of the period.
  /// @throws std::invalid_argument if command has a non-finite entry (the drone does not advance).
  Measurement Step(const dynamics::Input& command);

  const Measurement& measurement() const { return measurement_; }
  const Truth& truth() const { return truth_; }
  const SimConfig& config() const { return config_; }
  const DisturbanceField& field() const { return field_; }
  /// The discrete model (A_d, B_d) used for Truth::model_disturbance.
  const dynamics::DiscreteLinearModel& linear_model() const { return model_; }
  /// Steps taken.
  std::int64_t step_count() const { return steps_; }

 private:
  using Vector8 = Eigen::Matrix<double, 8, 1>;

  Vector8 Derivative(const Vector8& s, const dynamics::Input& u,
                     Eigen::Vector3d* disturbance) const;
  void SampleSensors();
  void Publish(double time_s);

  SimConfig config_;
  DisturbanceField field_;
  dynamics::DiscreteLinearModel model_;
  GaussianSource noise_;
  GaussianSource attitude_noise_;
  estimation::StateEstimator estimator_;
  Eigen::Vector3d mocap_position_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d attitude_sample_rad_ = Eigen::Vector2d::Zero();
  Vector8 s_ = Vector8::Zero();
  double rest_z_m_ = 0.0;
  std::int64_t steps_ = 0;
  Measurement measurement_;
  Truth truth_;
};

}  // namespace skyshield::sim
