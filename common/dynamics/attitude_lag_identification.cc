#include "dynamics/attitude_lag_identification.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::dynamics {

namespace {

bool IsFinite(const AttitudeTransition& s) {
  return std::isfinite(s.attitude_rad) && std::isfinite(s.commanded_rad) && std::isfinite(s.next_attitude_rad);
}

// τ = −T / ln a on a ∈ (0, 1), extended by its limits: 0 at a ≤ 0, +∞ at a ≥ 1.
double TimeConstantOfPole(double a, double period_s) {
  if (a <= 0.0) return 0.0;
  if (a >= 1.0) return std::numeric_limits<double>::infinity();
  return -period_s / std::log(a);
}

// θ_{k+1} = a θ_k + b θ_c,k by least squares; empty when the 2 × 2 normal matrix is singular.
std::optional<FreeAttitudeFit> FitFree(const std::vector<AttitudeTransition>& transitions) {
  // XᵀX = [Σθ² Σθθ_c; Σθθ_c Σθ_c²], Xᵀy = [Σθ θ⁺; Σθ_c θ⁺].
  double s_tt = 0.0, s_tc = 0.0, s_cc = 0.0, s_ty = 0.0, s_cy = 0.0;
  std::int64_t n = 0;
  for (const AttitudeTransition& s : transitions) {
    if (!IsFinite(s)) continue;
    s_tt += s.attitude_rad * s.attitude_rad;
    s_tc += s.attitude_rad * s.commanded_rad;
    s_cc += s.commanded_rad * s.commanded_rad;
    s_ty += s.attitude_rad * s.next_attitude_rad;
    s_cy += s.commanded_rad * s.next_attitude_rad;
    ++n;
  }
  const double det = s_tt * s_cc - s_tc * s_tc;
  if (n < 3 || !(det > 1e-12 * s_tt * s_cc)) return std::nullopt;
  FreeAttitudeFit fit;
  // [a; b] = (XᵀX)⁻¹ Xᵀy.
  fit.a = (s_cc * s_ty - s_tc * s_cy) / det;
  fit.b = (s_tt * s_cy - s_tc * s_ty) / det;
  double sum_sq = 0.0;
  for (const AttitudeTransition& s : transitions) {
    if (!IsFinite(s)) continue;
    const double e = s.next_attitude_rad - fit.a * s.attitude_rad - fit.b * s.commanded_rad;
    sum_sq += e * e;
  }
  fit.residual_rms_rad = std::sqrt(sum_sq / static_cast<double>(n));
  // Cov[a, b] = s² (XᵀX)⁻¹, s² = Σe² / (n − 2).
  const double s2 = sum_sq / static_cast<double>(n - 2);
  fit.a_std_error = std::sqrt(s2 * s_cc / det);
  fit.b_std_error = std::sqrt(s2 * s_tt / det);
  return fit;
}

}  // namespace

double StudentT975(double nu) {
  if (!(nu >= 1.0)) throw std::invalid_argument("StudentT975: needs nu >= 1, got " + std::to_string(nu));
  // Abramowitz & Stegun 26.7.5: t = z + g1(z)/ν + g2(z)/ν² + g3(z)/ν³ + g4(z)/ν⁴ with z = Φ⁻¹(0.975).
  const double z = 1.959963984540054;
  const double z2 = z * z;
  const double g1 = (z2 + 1.0) * z / 4.0;
  const double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
  const double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
  const double g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
  return z + g1 / nu + g2 / (nu * nu) + g3 / (nu * nu * nu) + g4 / (nu * nu * nu * nu);
}

AttitudeLagFit FitAttitudeLag(const std::vector<AttitudeTransition>& transitions, double period_s) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw std::invalid_argument("FitAttitudeLag: the control period must be finite and > 0, got " +
                                std::to_string(period_s) + " s");
  }
  AttitudeLagFit fit;
  // x_k = θ_k − θ_c,k, y_k = θ_{k+1} − θ_c,k.
  double s_xx = 0.0, s_xy = 0.0;
  for (const AttitudeTransition& s : transitions) {
    if (!IsFinite(s)) {
      ++fit.rejected_nonfinite;
      continue;
    }
    const double x = s.attitude_rad - s.commanded_rad;
    const double y = s.next_attitude_rad - s.commanded_rad;
    s_xx += x * x;
    s_xy += x * y;
    ++fit.samples;
  }
  if (fit.samples < kMinAttitudeLagSamples) {
    throw std::invalid_argument("FitAttitudeLag: " + std::to_string(fit.samples) + " finite transitions (" +
                                std::to_string(fit.rejected_nonfinite) + " non-finite skipped), needs at least " +
                                std::to_string(kMinAttitudeLagSamples));
  }
  if (!(s_xx > 0.0)) {
    throw std::invalid_argument("FitAttitudeLag: the attitude equals the command at every sample (sum of (theta - "
                                "theta_c)^2 is 0): the lag is not observable");
  }
  // â = Σ x y / Σ x².
  fit.a = s_xy / s_xx;
  if (!(fit.a > 0.0 && fit.a < 1.0)) {
    throw std::invalid_argument("FitAttitudeLag: the fitted pole a = " + std::to_string(fit.a) +
                                " is outside (0, 1): the data show no first-order lag theta' = (theta_c - theta)/tau");
  }
  double sum_sq = 0.0;
  for (const AttitudeTransition& s : transitions) {
    if (!IsFinite(s)) continue;
    const double e = (s.next_attitude_rad - s.commanded_rad) - fit.a * (s.attitude_rad - s.commanded_rad);
    sum_sq += e * e;
  }
  const double n = static_cast<double>(fit.samples);
  fit.residual_rms_rad = std::sqrt(sum_sq / n);
  // σ_a = s / √Σx², s² = Σe² / (n − 1); interval â ± t_{0.975, n−1} σ_a.
  fit.a_std_error = std::sqrt(sum_sq / (n - 1.0) / s_xx);
  const double half_width = StudentT975(n - 1.0) * fit.a_std_error;
  fit.a_low = fit.a - half_width;
  fit.a_high = fit.a + half_width;
  // τ = −T / ln a, increasing in a: the interval maps endpoint to endpoint.
  fit.tau_s = TimeConstantOfPole(fit.a, period_s);
  fit.tau_low_s = TimeConstantOfPole(fit.a_low, period_s);
  fit.tau_high_s = TimeConstantOfPole(fit.a_high, period_s);
  // dτ/da = T / (a ln² a).
  const double log_a = std::log(fit.a);
  fit.tau_std_error_s = period_s / (fit.a * log_a * log_a) * fit.a_std_error;
  fit.free_fit = FitFree(transitions);
  return fit;
}

AttitudeLagIdentification IdentifyAttitudeLag(const std::vector<AttitudeTransition>& roll,
                                              const std::vector<AttitudeTransition>& pitch, double period_s) {
  const auto fit_axis = [period_s](const std::vector<AttitudeTransition>& transitions, const char* axis) {
    try {
      return FitAttitudeLag(transitions, period_s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(axis) + ": " + e.what());
    }
  };
  AttitudeLagIdentification result;
  result.period_s = period_s;
  result.roll = fit_axis(roll, "roll");
  result.pitch = fit_axis(pitch, "pitch");
  std::vector<AttitudeTransition> both = roll;
  both.insert(both.end(), pitch.begin(), pitch.end());
  result.pooled = fit_axis(both, "pooled");
  return result;
}

}  // namespace skyshield::dynamics
