#pragma once

#include <Eigen/Core>

// The velocity estimate from motion-capture positions (DESIGN §6: "a velocity estimate as a real
// setup would give"): a constant-gain α-β tracker per axis.

namespace skyshield::estimation {

/// Gains of the α-β tracker.
struct AlphaBetaGains {
  double alpha = 0.0;
  double beta = 0.0;
};

/// The steady-state Kalman gains of the α-β tracker for the discrete white-noise-acceleration model
/// (a piecewise-constant random acceleration of standard deviation σ_a, position measurements of
/// standard deviation σ_n every T seconds), in terms of the tracking index λ = σ_a T² / σ_n
/// (Kalata 1984, "The tracking index: a generalized parameter for α-β and α-β-γ target trackers",
/// IEEE TAES 20(2); Bar-Shalom, Li & Kirubarajan 2001, "Estimation with Applications to Tracking
/// and Navigation", §6.5):
///   α = −(λ² + 8λ − (λ + 4) √(λ² + 8λ)) / 8,   β = (λ² + 4λ − λ √(λ² + 8λ)) / 4.
/// @param process_accel_std_mps2 σ_a > 0; @param measurement_std_m σ_n > 0; @param period_s T > 0.
/// @throws std::invalid_argument if an argument is not finite and > 0.
AlphaBetaGains AlphaBetaGainsFromTrackingIndex(double process_accel_std_mps2,
                                               double measurement_std_m, double period_s);

/// Per axis, at each measurement z_k every T seconds:
///   predict  x⁻ = x̂ + T v̂,  v⁻ = v̂;   residual r = z_k − x⁻;
///   correct  x̂ = x⁻ + α r,   v̂ = v⁻ + (β / T) r.
/// Stable iff 0 < α < 2 and 0 < β < 4 − 2α (Kalata 1984).
class AlphaBetaFilter {
 public:
  /// @param gains α, β within the stability region; @param period_s T > 0.
  /// @throws std::invalid_argument if a gain or the period is non-finite, or outside those ranges.
  AlphaBetaFilter(AlphaBetaGains gains, double period_s);

  /// Starts at position z with velocity v (no filtering on this call).
  /// @throws std::invalid_argument if z or v is non-finite.
  void Reset(const Eigen::Vector3d& z, const Eigen::Vector3d& v = Eigen::Vector3d::Zero());

  /// One measurement, T after the previous one.
  /// @throws std::invalid_argument if z is non-finite.
  void Update(const Eigen::Vector3d& z);

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }
  const AlphaBetaGains& gains() const { return gains_; }
  double period_s() const { return period_s_; }

 private:
  AlphaBetaGains gains_;
  double period_s_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace skyshield::estimation
