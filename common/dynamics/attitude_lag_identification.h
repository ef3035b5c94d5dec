#pragma once

#include <cstdint>
#include <optional>
#include <vector>

// Identification of the onboard attitude loop's time constant from flight data (DESIGN §6: the loop is a
// first-order lag per tilt axis, φ̇ = (φ_c − φ)/τ, θ̇ = (θ_c − θ)/τ).

namespace skyshield::dynamics {

/// One control period of one tilt axis: the attitude θ_k at the start, the command θ_c,k held from k to k+1
/// and the attitude θ_{k+1} at the end, rad.
struct AttitudeTransition {
  double attitude_rad = 0.0;
  double commanded_rad = 0.0;
  double next_attitude_rad = 0.0;
};

/// The unconstrained two-parameter fit θ_{k+1} = a θ_k + b θ_c,k, a check on the model's form: under the lag
/// model b = 1 − a.
struct FreeAttitudeFit {
  double a = 0.0;
  double b = 0.0;
  double a_std_error = 0.0;
  double b_std_error = 0.0;
  double residual_rms_rad = 0.0;
};

/// The fit of one axis (or of both pooled).
struct AttitudeLagFit {
  /// a = e^{−T/τ}, its standard error and its 95 % confidence interval [a_low, a_high].
  double a = 0.0;
  double a_std_error = 0.0;
  double a_low = 0.0;
  double a_high = 0.0;
  /// τ = −T / ln a and the image of [a_low, a_high] under that increasing map, s (a_high ≥ 1 gives +∞,
  /// a_low ≤ 0 gives 0).
  double tau_s = 0.0;
  double tau_low_s = 0.0;
  double tau_high_s = 0.0;
  /// First-order (delta-method) standard error of τ, s: |dτ/da| σ_a with dτ/da = T / (a ln² a).
  double tau_std_error_s = 0.0;
  /// RMS of the residuals e_k = (θ_{k+1} − θ_c,k) − a (θ_k − θ_c,k), rad.
  double residual_rms_rad = 0.0;
  std::int64_t samples = 0;
  /// Transitions skipped because one of their numbers was not finite.
  std::int64_t rejected_nonfinite = 0;
  /// Empty when θ_k and θ_c,k are collinear over the samples (the two-parameter fit is not determined).
  std::optional<FreeAttitudeFit> free_fit;
};

/// Roll, pitch and both pooled into one fit (one τ for the two axes).
struct AttitudeLagIdentification {
  AttitudeLagFit roll;
  AttitudeLagFit pitch;
  AttitudeLagFit pooled;
  double period_s = 0.0;
};

/// The fewest finite transitions a fit accepts.
inline constexpr std::int64_t kMinAttitudeLagSamples = 10;

/// Fits the lag's pole a by linear least squares on the exact zero-order-hold discretization of
/// θ̇ = (θ_c − θ)/τ at the control period T:
///   θ_{k+1} = a θ_k + (1 − a) θ_c,k,  a = e^{−T/τ},   i.e.   y_k = a x_k  with  y_k = θ_{k+1} − θ_c,k,
///   x_k = θ_k − θ_c,k,
///   â = Σ x_k y_k / Σ x_k²,   s² = Σ (y_k − â x_k)² / (n − 1),   σ_a = s / √(Σ x_k²),
/// the 95 % interval â ± t_{0.975, n−1} σ_a (Student's t; the errors taken independent with one variance), and
/// τ = −T / ln a with its interval the image of a's. Alongside, the free fit θ_{k+1} = a θ_k + b θ_c,k by
/// least squares (normal equations, covariance s² (XᵀX)⁻¹ with n − 2 degrees of freedom).
/// Transitions with a non-finite number are skipped and counted.
/// @param transitions one axis's (or both axes') transitions, any order.
/// @param period_s the control period T, s, finite and > 0.
/// @throws std::invalid_argument if period_s is not finite and > 0, if fewer than kMinAttitudeLagSamples
///         transitions are finite, if Σ x_k² = 0 (the attitude always equals the command: nothing to fit), or if
///         â ∉ (0, 1) (no first-order lag of that form: â ≥ 1 is no convergence to the command, â ≤ 0 an
///         oscillation or a faster-than-sampling response).
AttitudeLagFit FitAttitudeLag(const std::vector<AttitudeTransition>& transitions, double period_s);

/// FitAttitudeLag on roll, on pitch and on both pooled.
/// @throws std::invalid_argument as FitAttitudeLag, the message naming the axis.
AttitudeLagIdentification IdentifyAttitudeLag(const std::vector<AttitudeTransition>& roll,
                                              const std::vector<AttitudeTransition>& pitch, double period_s);

/// The two-sided 95 % quantile t_{0.975, ν} of Student's t with ν degrees of freedom, from the Cornish-Fisher
/// expansion about the normal quantile (Abramowitz & Stegun 1964, eq. 26.7.5; relative error below 1e-4 for
/// ν ≥ 5).
/// @throws std::invalid_argument if ν < 1.
double StudentT975(double nu);

}  // namespace skyshield::dynamics
