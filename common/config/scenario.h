#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/lqr_backup_controller.h"
#include "dynamics/prediction_model.h"
#include "dynamics/quadrotor_params.h"
#include "learning/dlu_config.h"
#include "learning/learning_controller.h"
#include "mission/flight_plan_config.h"
#include "shield/shield_params.h"
#include "sim/closed_loop_flight.h"
#include "sim/disturbance_envelope.h"
#include "sim/sim_config.h"

// A validated scenario (the schema is common/config/proto/scenario.proto): the libraries' own
// configuration structs, consistent with each other, so that every service and tool of a run can be
// built from one file.

namespace skyshield::config {

enum class ShieldMode {
  kRestrictive,  ///< the paper's baseline: always the worst-case envelope
  kLearned,      ///< DLU bounds (worst case during warm-up)
  kFixedBox,     ///< one state-independent box calibrated to a target verdict validity (Scenario::fixed_box)
  /// DLU bounds with dlu.bound_rule = CALIBRATED (adaptive conformal, dlu.validity_calibration) whatever the
  /// scenario's dlu.bound_rule says; the verifier and the policy treat it as kLearned.
  kLearnedCalibrated,
};

/// "restrictive", "learned", "fixed_box" or "learned_calibrated". With ParseShieldMode, the one conversion
/// between a mode and its text (JSON, command lines, file names).
const char* ShieldModeName(ShieldMode mode);
/// The mode named by ShieldModeName; std::nullopt for any other text.
std::optional<ShieldMode> ParseShieldMode(const std::string& name);
/// Every mode's name, in the order of the enum (for command-line checks and messages).
const std::vector<std::string>& ShieldModeNames();
/// The mode for people (report tables, figure legends, the page): "restrictive", "learned", "fixed box",
/// "learned, calibrated".
const char* ShieldModeLabel(ShieldMode mode);
/// kLearned or kLearnedCalibrated: the DLU's learned bounds are published (its bound rule applies).
bool IsLearnedMode(ShieldMode mode);

struct ScenarioSeeds {
  std::uint64_t simulation = 1;
  std::uint64_t policy_init = 1;
  std::uint64_t policy_sampling = 2;
};

struct ExperimentConfig {
  /// The loader's default when the scenario lists none: restrictive, fixed_box (only if the scenario has a
  /// fixed_box), learned, learned_calibrated.
  std::vector<ShieldMode> modes = {ShieldMode::kRestrictive, ShieldMode::kLearned, ShieldMode::kLearnedCalibrated};
  /// Flight i of a mode uses the simulation seed seeds.simulation + i.
  int flights_per_mode = 5;
};

/// Where the worst-case envelope came from.
struct EnvelopeProvenance {
  double margin = 1.25;
  std::vector<std::uint64_t> calibration_seeds;
  std::string text;
};

/// The fixed-box mode's W (scenario.proto FixedBox; sim/fixed_box_calibration.h), inside the worst-case
/// envelope, calibrated over windows of shield.horizon_steps steps.
struct FixedBoxConfig {
  sim::DisturbanceEnvelope box;
  double target_validity = 0.99;
  std::vector<std::uint64_t> calibration_seeds;
  std::string provenance;
};

/// The `crazyflie` block (scenario.proto Crazyflie): the gateway flies a Crazyflie over a CRTP link.
/// Where the Crazyflie backend's measured position comes from.
enum class CrazyflieStateSource {
  kOnboard,  ///< the onboard estimator, through the log stream
  kMocap,    ///< the latest `mocap_pose` of a motion-capture bridge (velocity and attitude stay onboard)
};

struct CrazyflieConfig {
  std::string uri;
  double low_battery_v = 3.0;
  double position_std_m = 0.002;
  double link_lost_after_s = 0.3;
  double thrust_a = 2.130295e-11, thrust_b = 1.032633e-6, thrust_c = 5.484560e-4;
  std::string toc_cache_dir;  ///< empty: the default cache directory
  double request_timeout_s = 0.1;
  CrazyflieStateSource state_source = CrazyflieStateSource::kOnboard;
  /// Real time: setpoints sent when the command arrives (true, "on_arrival") or at the next tick ("at_tick").
  bool setpoints_on_arrival = true;
  /// Real time: the control tick follows the log stream ("after_state", true, the default) or runs free ("free").
  bool tick_after_state = true;
};

struct Scenario {
  std::string name;
  std::string description;

  dynamics::QuadrotorParams quadrotor;
  double control_period_s = 0.02;
  control::LqrWeights lqr;
  /// Horizon, target set, U − u_hover, footprint and the world's walls as obstacles.
  shield::ShieldParams shield;
  /// The model the shield, the DLU's w_t, the LQR backup and the gateway's fail-safe use.
  dynamics::PredictionModelConfig prediction_model;
  /// Horizon = shield.horizon_steps, envelope = worst_case_envelope, restrictive = (mode ==
  /// kRestrictive).
  learning::DluConfig dlu;
  /// Action centre u_hover and half range from U (GaussianMlpConfig::ForInputBox), seeds from
  /// `seeds`.
  learning::LearningControllerConfig policy;
  /// Drone, world, field and sensors of the simulation (quadrotor and control period as above).
  sim::SimConfig sim;
  mission::FlightPlanConfig flight_plan;
  double max_duration_s = 900.0;
  /// False only when loaded for calibration without one (ScenarioFromProto's require_envelope);
  /// then worst_case_envelope and the DLU's envelope keep the DluConfig defaults.
  bool has_worst_case_envelope = true;
  sim::DisturbanceEnvelope worst_case_envelope;
  EnvelopeProvenance envelope_provenance;
  /// shield.min_bounds_fraction: the verifier widens the predictor's bounds to at least this share of the
  /// envelope's half-width per component and clips them into the envelope.
  double min_bounds_fraction = 0.05;
  /// Required when mode or an experiment mode is kFixedBox (RequireFixedBox).
  std::optional<FixedBoxConfig> fixed_box;
  ScenarioSeeds seeds;
  /// Present: the gateway's backend is this Crazyflie, not the simulated drone.
  std::optional<CrazyflieConfig> crazyflie;
  ShieldMode mode = ShieldMode::kLearned;
  ExperimentConfig experiment;

  /// The in-process flight of the scenario (sim/closed_loop_flight.h), with the envelope to check
  /// (none if has_worst_case_envelope is false).
  sim::FlightSetup MakeFlightSetup() const;
  /// `dlu` with restrictive set for `mode`, and bound_rule = CALIBRATED for kLearnedCalibrated (every other mode
  /// keeps dlu.bound_rule).
  learning::DluConfig DluConfigFor(ShieldMode mode) const;
  /// The fixed box, for a run in `mode` (only kFixedBox needs one).
  /// @throws util::InputError naming the field `fixed_box` if mode is kFixedBox and there is none.
  void RequireFixedBoxFor(ShieldMode mode) const;
};

}  // namespace skyshield::config
