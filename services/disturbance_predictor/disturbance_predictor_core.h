#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dynamics/linear_model.h"
#include "dynamics/prediction_model.h"
#include "dynamics/quadrotor_params.h"
#include "learning/disturbance_learning_unit.h"
#include "learning/dlu_config.h"
#include "loop/loop_messages.h"
#include "loop/loop_validation.h"
#include "sim/disturbance_envelope.h"
#include "util/latency_stats.h"

namespace skyshield::disturbance_predictor {

struct DisturbancePredictorConfig {
  std::string drone_id = "cf1";
  dynamics::QuadrotorParams quadrotor;
  double dt_s = 0.02;
  /// The model w_t is measured against (the verifier's): the DLU logs its states and learns from its features.
  dynamics::PredictionModelConfig prediction_model;
  /// Horizon, learned dimensions, k, worst-case envelope, warm-up, SGD. dlu.restrictive = the paper's baseline:
  /// always the worst-case envelope.
  learning::DluConfig dlu;
  /// The fixed-box mode (config::ShieldMode::kFixedBox): publish this box as the bounds of every state (kind
  /// kFixedBox) whatever the DLU learns; the DLU still observes, for its coverage log. Must lie inside the
  /// worst-case envelope.
  std::optional<sim::DisturbanceEnvelope> fixed_box;

  /// @throws std::invalid_argument if quadrotor or dlu is invalid (their Validate()).
  /// @throws std::invalid_argument if dt_s is not in (0, 1) s.
  /// @throws std::invalid_argument if drone_id is empty.
  /// @throws std::invalid_argument if fixed_box is invalid or not inside the worst-case envelope.
  /// @throws std::invalid_argument if the worst-case envelope exceeds loop::SampleLimits::max_abs_disturbance
  ///         (every verifier would reject the bounds).
  void Validate() const;
};

struct DisturbancePredictorCounters {
  uint64_t states = 0;            ///< accepted state samples
  uint64_t bounds = 0;            ///< disturbance_bounds samples produced
  uint64_t learned = 0;           ///< ... of kind LEARNED
  uint64_t worst_case = 0;        ///< ... of kind WORST_CASE
  uint64_t warmup = 0;            ///< ... of kind WARMUP
  uint64_t fixed_box = 0;         ///< ... of kind FIXED_BOX
  uint64_t gaps = 0;              ///< states after a gap in seq (history reset, nothing measured across it)
  uint64_t restarts = 0;          ///< states without an applied input (source NONE) after the first: history reset
  uint64_t observe_failures = 0;  ///< states the DLU refused (implausible): history reset, the envelope published
};

/// loop::BoundsKind of a DLU kind (LEARNED → kLearned, WORST_CASE → kWorstCase, WARMUP → kWarmup).
loop::BoundsKind ToLoopKind(learning::BoundsKind kind);

/// The disturbance predictor's logic without DDS (paper Fig. 1 "disturbance learning unit", §IV-C): for each
/// valid state(k) it feeds the DLU with x_k and the input u_{k−1} that the gateway applied from k−1 to k (carried
/// in state(k): state.applied, state.applied_source), so that the DLU measures
/// w_{k−1} = x_k − (A_d x_{k−1} + B_d (u_{k−1} − u_hover)) (paper §III-B), trains, and answers with
/// disturbance_bounds(k) = the DLU's box for w_k … w_{k+N−1}.
///
/// No disturbance is ever measured across a break: a gap in seq (a lost or rejected state), a state without an
/// applied input (applied_source NONE: the gateway's first state, or a restarted gateway) or a state the DLU
/// refuses resets the DLU's history (its models are kept); the bounds are then WORST_CASE until N+1 consecutive
/// states are observed (WARMUP while the models have not trained on enough samples).
///
/// Single-threaded and deterministic (no time-dependent behaviour; only the latency figure reads the clock).
class DisturbancePredictorCore {
 public:
  /// @throws std::invalid_argument if the config is invalid.
  explicit DisturbancePredictorCore(DisturbancePredictorConfig config);

  /// Observes a state and returns bounds(k), or nothing if the sample is rejected (counted in rejections()).
  std::optional<loop::BoundsSample> OnState(const loop::StateSample& state);

  const DisturbancePredictorCounters& counters() const { return counters_; }
  const loop::RejectionCounter& rejections() const { return rejections_; }
  /// Time of one Observe + PredictBounds, µs.
  const util::LatencyStats& predict_time_us() const { return predict_time_us_; }
  /// The DLU: coverage(), statistics(), log().
  const learning::DisturbanceLearningUnit& dlu() const { return dlu_; }
  const std::string& drone_id() const { return config_.drone_id; }

 private:
  loop::BoundsSample ToSample(const learning::DisturbanceBounds& bounds, uint64_t seq) const;
  void Count(loop::BoundsKind kind);

  DisturbancePredictorConfig config_;
  dynamics::PredictionModel prediction_;
  learning::DisturbanceLearningUnit dlu_;
  loop::SequenceGate state_gate_;
  /// seq of the newest state in the DLU's history (none after a reset).
  std::optional<uint64_t> last_observed_seq_;

  DisturbancePredictorCounters counters_;
  loop::RejectionCounter rejections_;
  util::LatencyStats predict_time_us_;
};

}  // namespace skyshield::disturbance_predictor
