#pragma once

#include <Eigen/Core>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"

namespace skyshield::control {

/// Diagonal LQR weights for the drone: Q = diag(q_diag) on the state error [p − p_g; v − v_g],
/// R = diag(r_diag) on the deviation input δu = [δf_T, φ, θ].
struct LqrWeights {
  Eigen::Matrix<double, 6, 1> q_diag;  ///< 1/m² (position), 1/(m/s)² (velocity); ≥ 0.
  Eigen::Vector3d r_diag;              ///< 1/N² (thrust), 1/rad² (roll, pitch); > 0.

  /// Largest position error (m) and velocity error (m/s) of Default().
  static constexpr double kDefaultMaxPositionErrorM = 0.2;
  static constexpr double kDefaultMaxVelocityErrorMps = 0.5;

  /// Bryson's rule (Bryson & Ho 1975, "Applied Optimal Control"; also Franklin, Powell &
  /// Emami-Naeini, "Feedback Control of Dynamic Systems", on LQR weight selection):
  /// Q_ii = 1 / x_i,max², R_jj = 1 / u_j,max², with x_max the largest acceptable excursion of each
  /// state and u_max the largest acceptable deviation input.
  /// @param max_state_deviation 6 entries, > 0 (m, m/s).
  /// @param max_input_deviation 3 entries, > 0 (N, rad, rad).
  /// @throws std::invalid_argument if any entry is non-finite or <= 0.
  static LqrWeights Bryson(const Eigen::Matrix<double, 6, 1>& max_state_deviation,
                           const Eigen::Vector3d& max_input_deviation);

  /// Bryson's rule with:
  /// - position 0.2 m: twice the paper's goal step (0.10 m, §IV-B), so that a goal step asks for
  ///   less than half of the input range (0.16 of 0.35 rad of tilt) and the backup acts unclipped,
  ///   where it is the optimal linear LQR, on every step the mission issues;
  /// - velocity 0.5 m/s: with the above, the loop at 50 Hz has only real closed-loop poles (no
  ///   overshoot; continuous equivalents −2.7 and −6.3 rad/s horizontally, −2.5 and −14.9 rad/s
  ///   vertically) and stays stable with an unmodelled first-order attitude lag of up to 0.3 s;
  /// - thrust min(thrust_max − m g, m g − thrust_min) (the symmetric part of U − u_hover: 0.243 N
  ///   for the defaults) and tilt max_tilt_rad: the whole input authority, so the gain uses U
  ///   before it clips.
  /// (Each of these properties is checked in tests/control.)
  /// @throws std::invalid_argument if params is invalid (QuadrotorParams::Validate).
  static LqrWeights Default(const dynamics::QuadrotorParams& params);

  /// @throws std::invalid_argument if q_diag has a non-finite or negative entry.
  /// @throws std::invalid_argument if r_diag has a non-finite or non-positive entry.
  void Validate() const;
};

/// The paper's replacement controller (§III, §IV-B: "a linear quadratic regulator designed
/// according to the undisturbed version of the linearized dynamics"): the infinite-horizon
/// discrete LQR of (A_d, B_d) with the weights above,
///   δu = clip_{U − u_hover}(−K (x − g)),   u = u_hover + δu,
/// K = (R + B_dᵀ S B_d)⁻¹ B_dᵀ S A_d from the stabilizing DARE solution S. Immutable after
/// construction, so it may be shared between threads.
class LqrBackupController {
 public:
  /// @param model discrete drone model, A_d 6 × 6 and B_d 6 × 3 (paper §IV-A), or 8 × 8 and 8 × 3 (the attitude-lag
  ///        model, dynamics::PlantModelKind::kAttitudeLag; its two attitude states get no weight, Q_ii = 0: the
  ///        detectable attitude modes are stable, so the DARE has its stabilizing solution); dt_s is not used.
  /// @param params the input box U and hover input.
  /// @param weights LQR weights.
  /// @throws std::invalid_argument if model.A_d is not 6 × 6 or 8 × 8, or model.B_d is not n × 3.
  /// @throws std::invalid_argument if model has a non-finite entry.
  /// @throws std::invalid_argument if params is invalid (QuadrotorParams::Validate).
  /// @throws std::invalid_argument if weights is invalid (LqrWeights::Validate).
  /// @throws std::invalid_argument if the DARE has no stabilizing solution for (A_d, B_d) (for
  ///         instance a zero B_d).
  LqrBackupController(const dynamics::DiscreteLinearModel& model,
                      const dynamics::QuadrotorParams& params, const LqrWeights& weights);

  /// −K (x − g), without clipping (the LQR action u^r of paper §III-A, the learner's target,
  /// before saturation).
  /// @param x state, @param goal goal state g (m, m/s; the model's n entries).
  /// @throws std::invalid_argument if x or goal has a non-finite entry or not n entries.
  /// @throws std::invalid_argument if x − g is so large that −K (x − g) overflows.
  Eigen::Vector3d UnclippedDeviationInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                          const Eigen::Ref<const Eigen::VectorXd>& goal) const;

  /// δu = −K (x − g) clipped componentwise into U − u_hover.
  /// @throws std::invalid_argument if x or goal has a non-finite entry.
  /// @throws std::invalid_argument if x − g is so large that −K (x − g) overflows.
  Eigen::Vector3d DeviationInput(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& goal) const;

  /// u = u_hover + DeviationInput(x, goal), always inside U.
  /// @throws std::invalid_argument if x or goal has a non-finite entry.
  /// @throws std::invalid_argument if x − g is so large that −K (x − g) overflows.
  dynamics::Input Command(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& goal) const;

  /// K, 3 × n.
  int state_dim() const { return static_cast<int>(K_.cols()); }
  const Eigen::MatrixXd& gain() const { return K_; }
  /// S, n × n, the DARE solution.
  const Eigen::MatrixXd& cost_to_go() const { return S_; }
  const dynamics::QuadrotorParams& params() const { return params_; }

 private:
  dynamics::QuadrotorParams params_;
  Eigen::MatrixXd K_;
  Eigen::MatrixXd S_;
  dynamics::Input hover_;
  Eigen::Vector3d delta_lower_;
  Eigen::Vector3d delta_upper_;
  dynamics::Input input_lower_;
  dynamics::Input input_upper_;
};

}  // namespace skyshield::control
