#include "disturbance_predictor_core.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace skyshield::disturbance_predictor {

void DisturbancePredictorConfig::Validate() const {
  quadrotor.Validate();
  dlu.Validate();
  if (!(dt_s > 0.0 && dt_s < 1.0)) {
    throw std::invalid_argument("DisturbancePredictorConfig: dt_s must be in (0, 1) s, got " + std::to_string(dt_s));
  }
  if (drone_id.empty()) throw std::invalid_argument("DisturbancePredictorConfig: empty drone_id");
  if (fixed_box) {
    fixed_box->Validate();
    if ((fixed_box->lower.array() < dlu.worst_case_lower.array()).any() ||
        (fixed_box->upper.array() > dlu.worst_case_upper.array()).any()) {
      throw std::invalid_argument("DisturbancePredictorConfig: the fixed box is not inside the worst-case envelope");
    }
  }
  const double limit = loop::SampleLimits{}.max_abs_disturbance;
  const double largest = std::max(dlu.worst_case_lower.cwiseAbs().maxCoeff(), dlu.worst_case_upper.cwiseAbs().maxCoeff());
  if (largest > limit) {
    throw std::invalid_argument("DisturbancePredictorConfig: worst-case envelope entry " + std::to_string(largest) +
                                " exceeds the bounds sample limit " + std::to_string(limit));
  }
}

loop::BoundsKind ToLoopKind(learning::BoundsKind kind) {
  switch (kind) {
    case learning::BoundsKind::LEARNED: return loop::BoundsKind::kLearned;
    case learning::BoundsKind::WORST_CASE: return loop::BoundsKind::kWorstCase;
    case learning::BoundsKind::WARMUP: return loop::BoundsKind::kWarmup;
  }
  return loop::BoundsKind::kWorstCase;
}

DisturbancePredictorCore::DisturbancePredictorCore(DisturbancePredictorConfig config)
    : config_((config.Validate(), std::move(config))),
      prediction_(config_.prediction_model, config_.quadrotor, config_.dt_s),
      dlu_(config_.dlu, prediction_.discrete().A_d, prediction_.discrete().B_d, config_.quadrotor.HoverInput()) {}

std::optional<loop::BoundsSample> DisturbancePredictorCore::OnState(const loop::StateSample& state) {
  if (!loop::AcceptState(state, config_.drone_id, state_gate_, rejections_)) return std::nullopt;
  ++counters_.states;
  const auto started = std::chrono::steady_clock::now();

  // w_{k−1} needs x_{k−1} and the input applied from k−1 to k: without either, start a new history.
  if (last_observed_seq_) {
    if (state.applied_source == loop::CommandSource::kNone) {
      dlu_.ResetHistory();
      ++counters_.restarts;
    } else if (state.seq != *last_observed_seq_ + 1) {
      dlu_.ResetHistory();
      ++counters_.gaps;
    }
  }
  try {
    // On the first state of a history the DLU does not use the input.
    dlu_.Observe(prediction_.StateOf(state.x, state.attitude_rad), state.applied);
    last_observed_seq_ = state.seq;
  } catch (const std::invalid_argument& e) {
    // Fail closed: forget the history (nothing is measured across this state); the DLU now gives the envelope.
    rejections_.Count("state", e.what());
    ++counters_.observe_failures;
    if (dlu_.log().num_states() > 0) dlu_.ResetHistory();
    last_observed_seq_.reset();
  }
  learning::DisturbanceBounds bounds = dlu_.PredictBounds();
  loop::BoundsSample sample = ToSample(bounds, state.seq);
  if (config_.fixed_box) {
    // The fixed-box mode: one state-independent W, every step (the DLU's answer is only logged).
    sample.lower = config_.fixed_box->lower;
    sample.upper = config_.fixed_box->upper;
    sample.mean.setZero();
    sample.std_dev = (config_.fixed_box->upper - config_.fixed_box->lower) / 2.0;
    sample.kind = loop::BoundsKind::kFixedBox;
  }
  Count(sample.kind);
  predict_time_us_.Add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count());
  return sample;
}

loop::BoundsSample DisturbancePredictorCore::ToSample(const learning::DisturbanceBounds& bounds, uint64_t seq) const {
  loop::BoundsSample sample;
  sample.drone_id = config_.drone_id;
  sample.state_seq = seq;
  sample.lower = bounds.lower;
  sample.upper = bounds.upper;
  sample.mean = bounds.mean;
  sample.std_dev = bounds.std;
  sample.kind = ToLoopKind(bounds.kind);
  return sample;
}

void DisturbancePredictorCore::Count(loop::BoundsKind kind) {
  ++counters_.bounds;
  switch (kind) {
    case loop::BoundsKind::kLearned: ++counters_.learned; break;
    case loop::BoundsKind::kWorstCase: ++counters_.worst_case; break;
    case loop::BoundsKind::kWarmup: ++counters_.warmup; break;
    case loop::BoundsKind::kFixedBox: ++counters_.fixed_box; break;
  }
}

}  // namespace skyshield::disturbance_predictor
