#include "metrics/estimate_accuracy.h"

#include <cmath>
#include <limits>
#include <map>

namespace skyshield::metrics {

void EstimateAccuracy::Merge(const EstimateAccuracy& o) {
  steps += o.steps;
  velocity_error_squares += o.velocity_error_squares;
  velocity_error_max_mps = velocity_error_max_mps.cwiseMax(o.velocity_error_max_mps);
  position_error_squares += o.position_error_squares;
  position_error_max_m = position_error_max_m.cwiseMax(o.position_error_max_m);
  outside_bound += o.outside_bound;
}

Eigen::Vector3d EstimateAccuracy::VelocityErrorRms() const {
  if (steps == 0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return (velocity_error_squares / static_cast<double>(steps)).cwiseSqrt();
}

Eigen::Vector3d EstimateAccuracy::PositionErrorRms() const {
  if (steps == 0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return (position_error_squares / static_cast<double>(steps)).cwiseSqrt();
}

double EstimateAccuracy::OutsideBoundShare() const {
  if (steps == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(outside_bound) / static_cast<double>(steps);
}

EstimateAccuracy MeasureEstimateAccuracy(const std::vector<loop::TimedSample>& samples, double error_sigmas) {
  std::map<uint64_t, const loop::StateSample*> states;
  std::map<uint64_t, const loop::TruthSample*> truths;
  for (const loop::TimedSample& timed : samples) {
    if (const auto* s = std::get_if<loop::StateSample>(&timed.sample)) states[s->seq] = s;
    if (const auto* t = std::get_if<loop::TruthSample>(&timed.sample)) truths[t->state_seq] = t;
  }
  EstimateAccuracy a;
  for (const auto& [seq, state] : states) {
    const auto t = truths.find(seq);
    if (t == truths.end()) continue;
    const Eigen::Vector3d e_p = (state->x.head<3>() - t->second->true_position_m).cwiseAbs();
    const Eigen::Vector3d e_v = (state->x.tail<3>() - t->second->true_velocity_mps).cwiseAbs();
    ++a.steps;
    a.position_error_squares += e_p.cwiseAbs2();
    a.velocity_error_squares += e_v.cwiseAbs2();
    a.position_error_max_m = a.position_error_max_m.cwiseMax(e_p);
    a.velocity_error_max_mps = a.velocity_error_max_mps.cwiseMax(e_v);
    a.outside_bound += (e_p.array() > error_sigmas * state->position_std_m.array()).any() ? 1 : 0;
  }
  return a;
}

}  // namespace skyshield::metrics
