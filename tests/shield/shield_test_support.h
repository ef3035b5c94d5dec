#pragma once

#include <random>

#include <Eigen/Core>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"
#include "shield/shield_params.h"
#include "zonotope/box.h"

namespace skyshield::shield::testing {

/// The drone's discrete model at 50 Hz (paper §IV-A, ZOH).
inline dynamics::DiscreteLinearModel DroneModel(const dynamics::QuadrotorParams& p = {}) {
  return dynamics::DiscretizeZeroOrderHold(dynamics::LinearizeAtHover(p), 0.02);
}

/// Default shield parameters for the drone: U from the quadrotor limits, no obstacles.
inline ShieldParams DroneShieldParams(const dynamics::QuadrotorParams& p = {}) {
  ShieldParams params;
  params.deviation_input_box = zonotope::Box(p.DeviationInputLower(), p.DeviationInputUpper());
  return params;
}

/// A symmetric per-step box: position error `pos` m, velocity error `vel` m/s per step.
inline zonotope::Box SymmetricW(double pos, double vel) {
  Eigen::VectorXd r(6);
  r << pos, pos, pos, vel, vel, vel;
  return zonotope::Box(-r, r);
}

inline Eigen::VectorXd UniformIn(const zonotope::Box& box, std::mt19937& rng) {
  Eigen::VectorXd out(box.dimension());
  for (int i = 0; i < box.dimension(); ++i) {
    out(i) = std::uniform_real_distribution<double>(box.lower()(i), box.upper()(i))(rng);
  }
  return out;
}

inline Eigen::VectorXd VertexOf(const zonotope::Box& box, std::mt19937& rng) {
  Eigen::VectorXd out(box.dimension());
  for (int i = 0; i < box.dimension(); ++i) out(i) = std::bernoulli_distribution(0.5)(rng) ? box.upper()(i) : box.lower()(i);
  return out;
}

}  // namespace skyshield::shield::testing
