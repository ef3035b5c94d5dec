#pragma once

#include <Eigen/Core>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"

// The model the shield predicts with, the DLU measures w_t against, and the LQR backup and the gateway's
// fail-safe are designed on (issue: "a prediction model with the onboard attitude loop", DESIGN §3).

namespace skyshield::dynamics {

/// Which linear model of the position loop.
enum class PlantModelKind {
  /// Paper §IV-A: x = [p; v] ∈ R⁶, the commanded attitude acts on the velocity at once.
  kPaperHover,
  /// The paper's model with the Crazyflie's onboard attitude loop as a first-order lag per tilt axis,
  ///   θ̇ = (θ_c − θ)/τ,  φ̇ = (φ_c − φ)/τ,
  /// x = [p; v; θ; φ] ∈ R⁸ (pitch drives v_x, roll drives v_y). The blocks stay exactly decoupled:
  /// {x, v_x, θ | θ_c}, {y, v_y, φ | φ_c} (3-D) and {z, v_z | f_T} (2-D; thrust acts without lag).
  kAttitudeLag,
};

/// "paper_hover" or "attitude_lag".
const char* PlantModelKindName(PlantModelKind kind);

/// Scenario block `prediction_model`.
struct PredictionModelConfig {
  PlantModelKind kind = PlantModelKind::kPaperHover;
  /// τ of the attitude lag, s (kAttitudeLag); identify it with `skyshield identify`.
  double attitude_time_constant_s = 0.05;
  /// Half-width of the per-step disturbance box on the two attitude states, rad (kAttitudeLag): the step-to-step
  /// change of the attitude estimate that the lag does not predict (the estimator's corrections). A fixed box,
  /// calibrated with the worst-case envelope (`skyshield fly --calibrate-envelope`); the DLU does not learn it.
  double attitude_disturbance_rad = 0.002;

  /// @throws std::invalid_argument if kind is not an enumerator, or (kAttitudeLag) τ is not finite in
  ///         (0, 1] s or attitude_disturbance_rad is not finite in [0, 0.1] rad.
  void Validate() const;
};

/// The state size of the attitude-lag model, and the index of its pitch (θ) and roll (φ) states.
inline constexpr int kLagStateSize = 8;
inline constexpr int kLagPitchStateIndex = 6;
inline constexpr int kLagRollStateIndex = 7;

/// The paper's model with the attitude lag (PlantModelKind::kAttitudeLag), continuous time, 8 × 8 and 8 × 3:
///   ṗ = v,  v̇_x = g θ,  v̇_y = −g φ,  v̇_z = δf_T/m,  θ̇ = (θ_c − θ)/τ,  φ̇ = (φ_c − φ)/τ.
/// @throws std::invalid_argument if p is invalid or τ is not finite and > 0.
ContinuousLinearModel LinearizeAtHoverWithAttitudeLag(const QuadrotorParams& p, double attitude_time_constant_s);

/// One prediction model: the discrete model of the configured kind at the control period, and the maps between
/// the 6-D paper state (what the policy, the goals and the DLU's bounds speak of) and the model's state.
/// Immutable; may be shared between threads.
class PredictionModel {
 public:
  /// @throws std::invalid_argument if config or params is invalid, or dt_s is not finite and > 0.
  PredictionModel(const PredictionModelConfig& config, const QuadrotorParams& params, double dt_s);

  const PredictionModelConfig& config() const { return config_; }
  const DiscreteLinearModel& discrete() const { return discrete_; }
  /// n: 6 (paper) or 8 (attitude lag).
  int state_dim() const { return static_cast<int>(discrete_.A_d.rows()); }

  /// The model state of a paper state and the drone's attitude [roll, pitch, yaw] (rad): x itself (paper), or
  /// [x; θ; φ] (attitude lag).
  Eigen::VectorXd StateOf(const State& x, const Eigen::Vector3d& attitude_rad) const;
  /// The same with the attitude as [roll, pitch] (the simulator's and the estimator's pair).
  Eigen::VectorXd StateOfRollPitch(const State& x, const Eigen::Vector2d& roll_pitch_rad) const {
    return StateOf(x, Eigen::Vector3d(roll_pitch_rad(0), roll_pitch_rad(1), 0.0));
  }
  /// Writes StateOf into `out` (resized to state_dim() if needed; no allocation when it has that size).
  void WriteStateOf(const State& x, const Eigen::Vector3d& attitude_rad, Eigen::VectorXd* out) const;
  /// The model state of a goal: the paper goal with a level attitude.
  Eigen::VectorXd GoalOf(const State& goal) const;

  /// Paper §III-B with this model: w_t = x_{t+1} − (A_d x_t + B_d δu_t), n-D.
  /// @throws std::invalid_argument if a vector has the wrong size or a non-finite entry.
  Eigen::VectorXd Disturbance(const Eigen::Ref<const Eigen::VectorXd>& x_t, const Eigen::Vector3d& delta_u_t,
                              const Eigen::Ref<const Eigen::VectorXd>& x_next) const;

  /// Half-widths of the recovery target T(x) in the model's coordinates: the paper's 6 (position, velocity),
  /// and for the attitude states 2 · max_tilt, which covers every attitude the input box allows wherever T is
  /// centred (|θ| ≤ max_tilt holds along any trajectory that starts there): the target does not constrain the
  /// attitude, as in the paper's 6-D target.
  /// @throws std::invalid_argument if paper_half_widths does not have 6 entries.
  Eigen::VectorXd TargetHalfWidths(const Eigen::Ref<const Eigen::VectorXd>& paper_half_widths) const;

  /// The per-step disturbance box in the model's coordinates from a 6-D box on [p; v]: the attitude states get
  /// ±attitude_disturbance_rad. Writes into lower/upper (resized if needed).
  void ExtendDisturbanceBox(const Eigen::Ref<const Eigen::VectorXd>& lower6, const Eigen::Ref<const Eigen::VectorXd>& upper6,
                            Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;

 private:
  PredictionModelConfig config_;
  QuadrotorParams params_;
  DiscreteLinearModel discrete_;
};

}  // namespace skyshield::dynamics
