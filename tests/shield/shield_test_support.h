#pragma once

#include <random>

#include <Eigen/Core>

#include "dynamics/linear_model.h"
#include "dynamics/quadrotor_params.h"
#include "shield/reachable_sets.h"
#include "shield/shield_params.h"
#include "zonotope/box.h"
#include "zonotope/disjointness.h"
#include "zonotope/zonotope.h"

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

/// Reference φ (paper eq. 14) from the public pieces, without the shield's blocks or scratch space: the full
/// Z_k (ForwardReachableSetsHeldInput), condition (a) with the zonotope library's exact disjointness and
/// condition (b) as `recoverable(k, Z_k)` for k ≥ 1.
template <class Recoverable>
bool ReferenceSafeWith(const dynamics::DiscreteLinearModel& model, const ShieldParams& params, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& du, const zonotope::Box& W, Recoverable recoverable) {
  if (!params.deviation_input_box.Contains(du)) return false;
  const int N = params.horizon_steps;
  const auto Z = ForwardReachableSetsHeldInput(model.A_d, model.B_d, x, du, W, N);
  const zonotope::Zonotope footprint =
      zonotope::Zonotope::FromBox(zonotope::Box(-params.footprint_half_extents_m, params.footprint_half_extents_m));
  for (int k = 0; k <= N; ++k) {
    const zonotope::Zonotope& Zk = Z[static_cast<size_t>(k)];
    const zonotope::Zonotope position = Zk.Project(params.position_indices).MinkowskiSum(footprint);
    for (const auto& obstacle : params.obstacles) {
      if (!zonotope::AreDisjoint(position, obstacle).disjoint) return false;
    }
    if (k > 0 && !recoverable(k, Zk)) return false;
  }
  return true;
}

}  // namespace skyshield::shield::testing
