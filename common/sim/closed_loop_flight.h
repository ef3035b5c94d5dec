#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/lqr_backup_controller.h"
#include "dynamics/prediction_model.h"
#include "dynamics/quadrotor_params.h"
#include "mission/flight_plan.h"
#include "sim/disturbance_envelope.h"
#include "sim/simulated_drone.h"

// One flight of the simulated drone through the flight plan, in-process (no DDS): the loop of
// `skyshield fly`, of the envelope calibration and of the tests (DESIGN §6).

namespace skyshield::sim {

/// Everything a flight needs (a scenario file provides it; see config/scenario.h).
struct FlightSetup {
  SimConfig sim;
  mission::FlightPlanConfig plan;
  control::LqrWeights lqr;
  /// The model the LQR is designed on and w_t is measured against (the shield's; dynamics/prediction_model.h).
  dynamics::PredictionModelConfig prediction_model;
  /// The flight stops, not completed, after this much simulated time, s (> 0).
  double max_duration_s = 900.0;
  /// When set, each measured w_t is checked against it (FlightSummary::envelope_check).
  std::optional<DisturbanceEnvelope> envelope;
  /// κ of the shield's grown footprint (ShieldParams::estimate_error_sigmas), for EstimateErrors (>= 0).
  double estimate_error_sigmas = 4.0;

  /// @throws std::invalid_argument if sim, plan or lqr is invalid, max_duration_s is not finite
  ///         and > 0, or estimate_error_sigmas is not finite and >= 0.
  void Validate() const;
};

/// The command for one step from the measurement and the plan's goal.
using Controller = std::function<dynamics::Input(const Measurement&, const mission::PlanStep&)>;

/// The paper's replacement controller alone (§III-A: "a linear quadratic regulator designed
/// according to the undisturbed version of the linearized dynamics") as a Controller: u =
/// lqr.Command(x̂, g) in the prediction model's coordinates (x̂ with the estimated attitude, g level). Both are
/// copied into the closure.
Controller MakeLqrController(const control::LqrBackupController& lqr, const dynamics::PredictionModel& model);

/// One control step, reported after it was applied.
struct FlightStepRecord {
  std::int64_t step = 0;
  /// t, the time of x̂_t.
  double time_s = 0.0;
  /// x̂_t, the measurement the command was computed from.
  dynamics::State measured = dynamics::State::Zero();
  /// σ̂ of the position estimate of `measured`, per axis, m.
  Eigen::Vector3d position_std_m = Eigen::Vector3d::Zero();
  /// x_t, the true state then.
  dynamics::State true_state = dynamics::State::Zero();
  /// Roll and pitch at t: the estimate's (Measurement::attitude_rad) and the true ones, rad.
  Eigen::Vector2d measured_attitude_rad = Eigen::Vector2d::Zero();
  Eigen::Vector2d true_attitude_rad = Eigen::Vector2d::Zero();
  mission::PlanStep plan;
  /// The controller's command and the command after saturation (what the drone did).
  dynamics::Input command = dynamics::Input::Zero();
  dynamics::Input applied = dynamics::Input::Zero();
  /// Mean air acceleration over [t, t + dt) (Truth::disturbance_accel_mps2).
  Eigen::Vector3d disturbance_accel_mps2 = Eigen::Vector3d::Zero();
  /// w_t on the true states with the prediction model, its [p; v] part (Truth::model_disturbance for the paper's).
  dynamics::State true_w = dynamics::State::Zero();
  /// w_t = x̂_{t+1} − (A_d x̂_t + B_d δu_t) on the MEASURED states with the prediction model (FlightSetup::
  /// prediction_model), what the shield and the DLU see: its [p; v] part.
  dynamics::State measured_w = dynamics::State::Zero();
  /// Its attitude part [pitch, roll] (the attitude-lag model; zero with the paper's).
  Eigen::Vector2d measured_attitude_w = Eigen::Vector2d::Zero();
  /// The floor held the drone during the step (w_t is not a flight disturbance then).
  bool ground_contact = false;
  /// Wall clearance over the step, m.
  double wall_clearance_m = 0.0;
  double confinement = 0.0;
};

/// Root mean square of the horizontal and vertical per-step disturbance components in one region.
struct RegionDisturbance {
  std::int64_t steps = 0;
  /// RMS of the measured w_t velocity components (vx, vy, vz), m/s per step.
  Eigen::Vector3d measured_w_velocity_rms = Eigen::Vector3d::Zero();
  /// RMS of the true air acceleration (x, y, z), m/s².
  Eigen::Vector3d true_accel_rms_mps2 = Eigen::Vector3d::Zero();
};

/// The state estimate x̂ against the true state over a flight's airborne steps, per axis x, y, z.
struct EstimateErrors {
  std::int64_t steps = 0;
  Eigen::Vector3d velocity_error_rms_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_error_max_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_rms_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_max_m = Eigen::Vector3d::Zero();
  /// The position part of the measured w_t: maximum and 99.9th percentile (nearest rank) of |w_p|, m per step.
  Eigen::Vector3d position_w_max_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_w_p999_m = Eigen::Vector3d::Zero();
  /// Steps whose true position left x̂ ± κ σ̂ on some axis (κ = FlightSetup::estimate_error_sigmas, σ̂ the
  /// estimator's position standard deviation), over steps.
  double outside_margin_share = 0.0;
};

struct FlightSummary {
  /// The plan finished (landed) without collision.
  bool completed = false;
  bool collided = false;
  CollisionKind collision = CollisionKind::kNone;
  /// Name of the wall piece hit (empty otherwise).
  std::string collision_wall;
  /// A goal timed out, or max_duration_s was reached.
  bool timed_out = false;
  /// Smallest footprint-to-wall clearance over the flight, m (+∞ without walls).
  double min_clearance_m = 0.0;
  double duration_s = 0.0;
  std::int64_t steps = 0;
  /// Plan index reached and the plan's length (take-off + traverse goals + landing).
  int plan_index = 0;
  int plan_length = 0;
  /// ‖p − p_g‖₂ of the TRUE position to the goal over the traverse phase: RMS and maximum, m.
  double tracking_error_rms_m = 0.0;
  double tracking_error_max_m = 0.0;
  /// Traverse-phase statistics before the canyon (y < entrance) and in its narrow part, by the
  /// measured y.
  RegionDisturbance open_space;
  RegionDisturbance narrow_part;
  /// Measured w_t of the airborne steps against FlightSetup::envelope (empty counts without one).
  EnvelopeCheck envelope_check;
  /// The gateway's state estimate against the truth over the airborne steps (DESIGN §3, §6).
  EstimateErrors estimate;
};

/// Flies the plan: the drone starts at rest on the floor at the plan's (x₀, y₀); each step the plan
/// gets x̂_t (FlightPlan::Update), the controller its command, the drone one period. Stops when the
/// plan finishes (completed), a goal times out or max_duration_s passes (timed out), or the drone
/// collides (collided; never hidden). `on_step` sees every step.
/// @param seed the simulation seed (SimulatedDrone).
/// @throws std::invalid_argument if setup is invalid (FlightSetup::Validate) or the controller
///         returns a non-finite command.
FlightSummary FlyClosedLoop(const FlightSetup& setup, std::uint64_t seed,
                            const Controller& controller,
                            const std::function<void(const FlightStepRecord&)>& on_step = {});

/// FlyClosedLoop with MakeLqrController on the prediction model at the control period.
FlightSummary FlyWithLqr(const FlightSetup& setup, std::uint64_t seed,
                         const std::function<void(const FlightStepRecord&)>& on_step = {});

/// The result of CalibrateEnvelope.
struct EnvelopeCalibration {
  DisturbanceEnvelope envelope;
  /// max_t |w_t,i| over the calibration samples.
  dynamics::State largest_abs_w = dynamics::State::Zero();
  /// max_t |w_t,i| of the attitude states [pitch, roll] (attitude-lag model; zero with the paper's), and the
  /// half-width margin · max of the two: prediction_model.attitude_disturbance_rad.
  Eigen::Vector2d largest_abs_attitude_w = Eigen::Vector2d::Zero();
  double attitude_disturbance_rad = 0.0;
  double margin = 1.0;
  std::vector<std::uint64_t> seeds;
  /// Airborne steps used (ground-contact steps excluded).
  std::int64_t samples = 0;
  /// Flights that did not complete (collided or timed out); their airborne steps still count.
  int failed_flights = 0;
};

/// DESIGN §6: flies the LQR through the plan once per seed, collects the measured w_t of every
/// airborne step (excluding steps with floor contact, where the linear model does not apply) and
/// returns EnvelopeFromSamples(samples, margin).
/// @throws std::invalid_argument if seeds is empty, margin < 1, or setup is invalid.
EnvelopeCalibration CalibrateEnvelope(const FlightSetup& setup,
                                      const std::vector<std::uint64_t>& seeds, double margin);

}  // namespace skyshield::sim
