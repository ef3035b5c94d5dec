#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/prediction_model.h"
#include "loop/loop_messages.h"
#include "loop/loop_sample.h"

// A flight as a table indexed by control step (paper §III-B: the measured disturbance w_k of each step), built
// from its samples alone: what the experiment's measures and figures are computed from.

namespace skyshield::metrics {

/// One control step k of a flight, everything the topics said about it, aligned by state seq. Each part is
/// optional: a recording may lack a sample (a lost best-effort sample, a fail-safe step without a command).
struct FlightStep {
  uint64_t seq = 0;
  double sim_time_s = 0.0;
  dynamics::State x = dynamics::State::Zero();  ///< the measured state (what the shield saw)
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();  ///< the estimated attitude [roll, pitch, yaw] (state)
  Eigen::Vector3d position_std_m = Eigen::Vector3d::Zero();  ///< σ̂ of the position estimate (state)
  loop::CommandSource applied_source = loop::CommandSource::kNone;  ///< who produced the input of k−1 → k

  std::optional<loop::CommandSample> command;    ///< the verifier's answer for k
  std::optional<loop::BoundsSample> bounds;      ///< W for k (covers w_k … w_{k+N−1})
  std::optional<loop::ProposalSample> proposal;  ///< the policy's proposal for k
  std::optional<loop::TruthSample> truth;        ///< simulation only
  std::optional<loop::GoalSample> goal;          ///< the goal in force at k (newest goal with seq ≤ k)
  /// Paper §III-B: w_k = x_{k+1} − (A_d x_k + B_d δu_k) with the prediction model, δu_k the input the gateway
  /// applied from k to k+1 (carried by state k+1); its [p; v] part. Empty for the last step and when state k+1 is
  /// missing.
  std::optional<dynamics::State> w;
  /// Its attitude part [pitch, roll] (attitude-lag model; zero with the paper's); set with w.
  Eigen::Vector2d attitude_w = Eigen::Vector2d::Zero();
};

/// A flight as a step-indexed table, built from its samples (a recording or a live capture).
struct FlightTrace {
  std::string drone_id;
  std::optional<loop::WorldSample> world;
  std::vector<FlightStep> steps;  ///< ascending seq, one per state sample (duplicates keep the first)
};

/// Builds the table of one drone's flight.
/// @param samples  the flight's samples in receive order (other drones' samples are ignored: the drone is the
///                 one of the first state sample).
/// @param model    the prediction model the shield and the DLU use (the scenario's prediction_model).
/// @param u_hover  hover input, δu = u − u_hover.
FlightTrace BuildFlightTrace(const std::vector<loop::TimedSample>& samples, const dynamics::PredictionModel& model,
                             const dynamics::Input& u_hover);

}  // namespace skyshield::metrics
