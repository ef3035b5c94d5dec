#pragma once

// A synthetic flight for the learning tests and benchmark: the exact discretized linear model plus
// a known disturbance field that varies smoothly with position, flown by a fixed PD-like gain.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "learning/dlu_config.h"
#include "learning/hover_linear_model.h"
#include "learning/learning_types.h"

namespace skyshield::learning::testing {

inline constexpr double kDtS = 0.02;
inline constexpr double kMassKg = 0.032;
inline constexpr double kGravity = 9.81;

/// A stabilizing gain for δu = −K (x − g) on the hover model: per axis v̇ = −kp e − kd ė with
/// kp = 4, kd = 3 (x via pitch, y via roll, z via thrust).
inline Eigen::Matrix<double, 3, 6> TeacherGain() {
  const double kp = 4.0, kd = 3.0;
  Eigen::Matrix<double, 3, 6> K = Eigen::Matrix<double, 3, 6>::Zero();
  K(0, 2) = kMassKg * kp;
  K(0, 5) = kMassKg * kd;
  K(1, 1) = -kp / kGravity;
  K(1, 4) = -kd / kGravity;
  K(2, 0) = kp / kGravity;
  K(2, 3) = kd / kGravity;
  return K;
}

/// Mean per-step velocity disturbance at a position (m/s per step): a push along y that reverses
/// across y = 1 m, a sideways push that oscillates with y, a down-draft that grows with y.
inline State FieldMean(const State& x) {
  State w = State::Zero();
  const double y = x(1);
  w(3) = 0.004 * std::sin(3.0 * y);
  w(4) = 0.008 * std::tanh((y - 1.0) / 0.3);
  w(5) = -0.002 * (1.0 + 0.5 * y);
  return w;
}

/// Standard deviation of the per-step velocity noise: calm near y = 0, turbulent near y = 2.
inline double FieldNoiseStd(const State& x) { return 0.0005 + 0.0006 * std::max(0.0, x(1)); }

struct SyntheticFlight {
  std::vector<State> states;
  std::vector<Input> inputs;        // inputs[t] applied from t to t + 1
  std::vector<State> disturbances;  // the true w_t
  HoverLinearModel model;
};

/// y goes from 0 to 2 m and back (period 1200 steps), x sways ±0.2 m, z holds 0.5 m.
inline SyntheticFlight SimulateSyntheticFlight(int steps, unsigned seed) {
  SyntheticFlight f;
  f.model = MakeHoverLinearModel(kDtS, kMassKg, kGravity);
  const Eigen::Matrix<double, 3, 6> K = TeacherGain();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  State x = State::Zero();
  x(2) = 0.5;
  for (int t = 0; t < steps; ++t) {
    State g = State::Zero();
    g(0) = 0.2 * std::sin(2.0 * M_PI * t / 700.0);
    g(1) = 1.0 - std::cos(2.0 * M_PI * t / 1200.0);
    g(2) = 0.5;
    const Input du = -K * (x - g);
    const Input u = f.model.u_hover + du;
    State w = FieldMean(x);
    const double s = FieldNoiseStd(x);
    for (int i = 3; i < 6; ++i) w(i) += s * normal(rng);
    for (int i = 0; i < 3; ++i) w(i) += 1e-4 * normal(rng);  // small position model error
    f.states.push_back(x);
    f.inputs.push_back(u);
    f.disturbances.push_back(w);
    x = f.model.A_d * x + f.model.B_d * du + w;
  }
  return f;
}

/// Worst-case envelope for the synthetic field: ±0.03 m/s per step in velocity, ±0.001 m in
/// position (true |w| stays below about 0.016 and 0.0005).
inline void SetSyntheticEnvelope(DluConfig* cfg) {
  cfg->worst_case_lower << -0.001, -0.001, -0.001, -0.03, -0.03, -0.03;
  cfg->worst_case_upper << 0.001, 0.001, 0.001, 0.03, 0.03, 0.03;
}

}  // namespace skyshield::learning::testing
