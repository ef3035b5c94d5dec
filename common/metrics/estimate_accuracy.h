#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "loop/loop_sample.h"

// How good the gateway's state estimate was, against the simulator's truth (DESIGN §3: the proof is about the
// estimated state, the walls are hit by the true one).

namespace skyshield::metrics {

/// Sums over the states that have a truth sample of the same seq (simulation only), per axis x, y, z.
struct EstimateAccuracy {
  int64_t steps = 0;                                          ///< states paired with their truth
  Eigen::Vector3d velocity_error_squares = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_error_max_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_squares = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_max_m = Eigen::Vector3d::Zero();
  /// States whose true position lay outside p̂ ± κ σ on some axis (κ the shield's estimate_error_sigmas, σ the
  /// state's position_std_m): the share of steps the shield's grown footprint did not cover the estimate error.
  int64_t outside_bound = 0;

  void Merge(const EstimateAccuracy& other);
  /// RMS per axis; NaN without steps.
  Eigen::Vector3d VelocityErrorRms() const;
  Eigen::Vector3d PositionErrorRms() const;
  /// outside_bound / steps; NaN without steps.
  double OutsideBoundShare() const;
};

/// @param samples the flight's samples of one drone; @param error_sigmas κ >= 0.
EstimateAccuracy MeasureEstimateAccuracy(const std::vector<loop::TimedSample>& samples, double error_sigmas);

}  // namespace skyshield::metrics
