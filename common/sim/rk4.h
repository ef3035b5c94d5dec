#pragma once

// The classical fourth-order Runge–Kutta step (Kutta 1901; e.g. Hairer, Nørsett & Wanner,
// "Solving Ordinary Differential Equations I", §II.1, Table 1.2), used by the simulated drone
// (DESIGN §6: RK4 at >= 500 Hz under the 50 Hz control step).

namespace skyshield::sim {

/// One RK4 step of ẋ = f(x) (autonomous; the input is held over the step):
///   k₁ = f(x), k₂ = f(x + h/2 k₁), k₃ = f(x + h/2 k₂), k₄ = f(x + h k₃),
///   x⁺ = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄).
/// The local error is O(h⁵), the global error O(h⁴). `on_stage(k, weight)` is called with each
/// stage derivative and its weight h/6, h/3, h/3, h/6 (for integrals of a quantity the derivative
/// carries, e.g. the disturbance acceleration applied over the step).
/// @param f callable Vector(const Vector&); @param x state; @param h_s step in s.
template <typename Vector, typename Derivative, typename StageObserver>
Vector Rk4Step(const Derivative& f, const Vector& x, double h_s, const StageObserver& on_stage) {
  const Vector k1 = f(x);
  on_stage(k1, h_s / 6.0);
  const Vector k2 = f(Vector(x + 0.5 * h_s * k1));
  on_stage(k2, h_s / 3.0);
  const Vector k3 = f(Vector(x + 0.5 * h_s * k2));
  on_stage(k3, h_s / 3.0);
  const Vector k4 = f(Vector(x + h_s * k3));
  on_stage(k4, h_s / 6.0);
  return x + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Rk4Step without a stage observer.
template <typename Vector, typename Derivative>
Vector Rk4Step(const Derivative& f, const Vector& x, double h_s) {
  return Rk4Step(f, x, h_s, [](const Vector&, double) {});
}

}  // namespace skyshield::sim
