#include "learning/disturbance_learning_unit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "learning/dlu_samples.h"

namespace skyshield::learning {

DisturbanceLearningUnit::DisturbanceLearningUnit(const DluConfig& config,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& B_d,
                                                 const Input& u_hover)
    : config_((config.Validate(), config)),
      log_(config.log_capacity, A_d, B_d, u_hover),
      box_windows_(config.horizon) {
  const int n_features = DluFeatureCount(config_.horizon, log_.state_dim());
  models_.reserve(config_.learned_dimensions.size());
  for (int dim : config_.learned_dimensions) {
    models_.push_back(DimensionModel{dim, OnlineStandardScaler(n_features),
                                     SgdRegressor(n_features, config_.sgd),
                                     SgdRegressor(n_features, config_.sgd),
                                     KSigmaCalibrator(config_.calibration, config_.k_sigma),
                                     MakeValidityScale()});
  }
  features_.resize(n_features);
  standardized_.resize(n_features);
  bounds_ = WorstCaseBounds(config_.restrictive ? BoundsKind::WORST_CASE : BoundsKind::WARMUP);
}

AdaptiveConformalScale DisturbanceLearningUnit::MakeValidityScale() const {
  const ValidityCalibrationConfig& v = config_.validity_calibration;
  return AdaptiveConformalScale(config_.PerDimensionWindowMissTarget(), v.gamma, config_.k_sigma, v.k_min, v.k_max);
}

double DisturbanceLearningUnit::ScaleOf(const DimensionModel& m) const {
  switch (config_.bound_rule) {
    case BoundRule::kPaperK3:
      break;
    case BoundRule::kWindowedCoverage:
      return m.calibrator.k();
    case BoundRule::kCalibrated:
      return m.validity_scale.k();
  }
  return config_.k_sigma;
}

void DisturbanceLearningUnit::ScoreClosedWindows(const State& w) {
  // w_{t−1} joins the windows of the LEARNED boxes for steps t−N … t−1; the box for t−N has now seen
  // w_{t−N} … w_{t−1}: miss_i = some of them left [lower_i, upper_i].
  for (const WindowOutcome& outcome : box_windows_.Observe(w)) {
    for (DimensionModel& m : models_) m.validity_scale.Update(outcome.missed[m.dim]);
  }
}

DisturbanceBounds DisturbanceLearningUnit::WorstCaseBounds(BoundsKind kind) const {
  DisturbanceBounds b;
  b.lower = config_.worst_case_lower;
  b.upper = config_.worst_case_upper;
  b.mean = 0.5 * (b.lower + b.upper);
  b.std = 0.5 * (b.upper - b.lower) / config_.k_sigma;
  b.kind = kind;
  return b;
}

void DisturbanceLearningUnit::Observe(const Eigen::Ref<const Eigen::VectorXd>& x, const Input& u_applied) {
  if (x.size() != log_.state_dim()) {
    throw std::invalid_argument("DisturbanceLearningUnit::Observe: the state must have " +
                                std::to_string(log_.state_dim()) + " entries, got " + std::to_string(x.size()));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument("DisturbanceLearningUnit::Observe: non-finite state");
  }
  if (!u_applied.allFinite()) {
    throw std::invalid_argument("DisturbanceLearningUnit::Observe: non-finite applied input");
  }
  if (x.cwiseAbs().maxCoeff() > config_.max_abs_value ||
      u_applied.cwiseAbs().maxCoeff() > config_.max_abs_value) {
    throw std::invalid_argument(
        "DisturbanceLearningUnit::Observe: implausible state or input (an entry exceeds "
        "max_abs_value = " +
        std::to_string(config_.max_abs_value) + ")");
  }
  if (log_.num_states() > 0) {
    const State w = log_.DisturbanceFor(x, u_applied);
    if (!w.allFinite()) {
      throw std::invalid_argument("DisturbanceLearningUnit::Observe: the disturbance overflows");
    }
    // Score w_{t−1} against the bounds that were in force for step t−1.
    coverage_.in_force.Add(w, bounds_.lower, bounds_.upper);
    coverage_.worst_case.Add(w, config_.worst_case_lower, config_.worst_case_upper);
    if (bounds_.kind == BoundsKind::LEARNED) {
      coverage_.learned.Add(w, bounds_.lower, bounds_.upper);
      if (config_.bound_rule == BoundRule::kWindowedCoverage) {
        for (DimensionModel& m : models_) {
          m.calibrator.Record(w(m.dim), bounds_.mean(m.dim), bounds_.std(m.dim));
        }
      }
    }
    if (config_.bound_rule == BoundRule::kCalibrated) ScoreClosedWindows(w);
  }
  log_.Append(x, u_applied);
  ++statistics_.observations;
  Train();
  bounds_ = ComputeBounds();
  if (config_.bound_rule == BoundRule::kCalibrated && bounds_.kind == BoundsKind::LEARNED) {
    box_windows_.Open(static_cast<std::uint64_t>(statistics_.observations), bounds_.lower, bounds_.upper);
  }
}

void DisturbanceLearningUnit::Train() {
  DisturbanceMoments target;
  for (DimensionModel& m : models_) {
    if (!BuildTrainableDluSample(log_, config_.horizon, m.dim, &features_, &target)) return;
    try {
      m.scaler.PartialFit(features_);
      m.scaler.Transform(features_, &standardized_);
      if (!standardized_.allFinite()) {
        FailModel(&m);  // the standardizer's statistics overflowed
        continue;
      }
      const double n1 = static_cast<double>(m.samples_trained + 1);
      const double c_mean = m.mean_target_mean + (target.mean - m.mean_target_mean) / n1;
      const double c_std = m.std_target_mean + (target.std - m.std_target_mean) / n1;
      // With center_targets the regressors fit y − ȳ (ȳ the running target mean including this
      // sample, as the feature standardizer includes it); otherwise y itself.
      const double off = config_.center_targets ? 1.0 : 0.0;
      m.mean_model.PartialFit(standardized_, target.mean - off * c_mean);
      m.std_model.PartialFit(standardized_, target.std - off * c_std);
      m.mean_target_mean = c_mean;
      m.std_target_mean = c_std;
    } catch (const SgdDivergedError&) {
      FailModel(&m);
      continue;
    }
    ++m.samples_trained;
    ++statistics_.samples_trained;
    if (m.recovering && m.samples_trained >= config_.min_training_samples) m.recovering = false;
  }
}

void DisturbanceLearningUnit::FailModel(DimensionModel* model) {
  model->scaler.Reset();
  model->mean_model.Reset();
  model->std_model.Reset();
  model->calibrator = KSigmaCalibrator(config_.calibration, config_.k_sigma);
  model->validity_scale = MakeValidityScale();
  model->mean_target_mean = 0.0;
  model->std_target_mean = 0.0;
  model->samples_trained = 0;
  model->recovering = true;
  ++statistics_.model_failures;
}

DisturbanceBounds DisturbanceLearningUnit::ComputeBounds() {
  if (config_.restrictive || models_.empty()) return WorstCaseBounds(BoundsKind::WORST_CASE);
  bool warming_up = false;
  for (const DimensionModel& m : models_) {
    if (m.recovering) return WorstCaseBounds(BoundsKind::WORST_CASE);
    if (m.samples_trained < config_.min_training_samples) warming_up = true;
  }
  if (warming_up) return WorstCaseBounds(BoundsKind::WARMUP);
  if (log_.num_states() < config_.horizon + 1) return WorstCaseBounds(BoundsKind::WORST_CASE);

  DisturbanceBounds b = WorstCaseBounds(BoundsKind::LEARNED);
  for (DimensionModel& m : models_) {
    BuildCurrentDluFeatures(log_, config_.horizon, m.dim, &features_);
    m.scaler.Transform(features_, &standardized_);
    // μ̂ = ȳ_μ + f_μ(z), σ̂ = ȳ_σ + f_σ(z) (ȳ = 0 without center_targets).
    const double off = config_.center_targets ? 1.0 : 0.0;
    const double mu = off * m.mean_target_mean + m.mean_model.Predict(standardized_);
    const double sigma_raw = off * m.std_target_mean + m.std_model.Predict(standardized_);
    const double lo = config_.worst_case_lower(m.dim);
    const double hi = config_.worst_case_upper(m.dim);
    const double width = hi - lo;
    // A failed model: non-finite, or contradicting the a-priori envelope (a mean further than one
    // envelope width outside it, or a std above its width).
    if (!std::isfinite(mu) || !std::isfinite(sigma_raw) || mu < lo - width || mu > hi + width ||
        sigma_raw > width) {
      FailModel(&m);
      return WorstCaseBounds(BoundsKind::WORST_CASE);
    }
    // σ̂ >= 0; W_i = [μ̂ − kσ̂, μ̂ + kσ̂] ∩ envelope (clipped).
    const double sigma = std::max(0.0, sigma_raw);
    const double k = ScaleOf(m);
    b.mean(m.dim) = mu;
    b.std(m.dim) = sigma;
    b.lower(m.dim) = std::clamp(mu - k * sigma, lo, hi);
    b.upper(m.dim) = std::clamp(mu + k * sigma, lo, hi);
  }
  return b;
}

void DisturbanceLearningUnit::ResetHistory() {
  log_.Clear();
  box_windows_.Abandon();  // no w is measured across the gap: the open windows cannot be decided
  ++statistics_.history_resets;
  bounds_ = ComputeBounds();
}

const DisturbanceLearningUnit::DimensionModel& DisturbanceLearningUnit::Model(int dim) const {
  for (const DimensionModel& m : models_) {
    if (m.dim == dim) return m;
  }
  throw std::invalid_argument("DisturbanceLearningUnit: dimension " + std::to_string(dim) +
                              " has no learned model");
}

double DisturbanceLearningUnit::k_sigma(int dim) const { return ScaleOf(Model(dim)); }

const AdaptiveConformalScale& DisturbanceLearningUnit::validity_scale(int dim) const {
  return Model(dim).validity_scale;
}

const SgdRegressor& DisturbanceLearningUnit::mean_model(int dim) const {
  return Model(dim).mean_model;
}

const SgdRegressor& DisturbanceLearningUnit::std_model(int dim) const {
  return Model(dim).std_model;
}

const OnlineStandardScaler& DisturbanceLearningUnit::feature_scaler(int dim) const {
  return Model(dim).scaler;
}

}  // namespace skyshield::learning
