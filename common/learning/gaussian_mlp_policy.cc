#include "learning/gaussian_mlp_policy.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace skyshield::learning {
namespace {

using MatMap = Eigen::Map<const Eigen::MatrixXd>;
using MutMatMap = Eigen::Map<Eigen::MatrixXd>;

double Uniform(std::mt19937_64* rng, double lo, double hi) {
  // 53 random bits → [0, 1), portable across standard libraries.
  const double u = static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

}  // namespace

GaussianMlpConfig GaussianMlpConfig::ForInputBox(const Input& u_hover, const Input& u_min,
                                                 const Input& u_max) {
  if (!u_hover.allFinite() || !u_min.allFinite() || !u_max.allFinite()) {
    throw std::invalid_argument("GaussianMlpConfig::ForInputBox: non-finite input box or hover");
  }
  if (!((u_min.array() < u_hover.array()).all() && (u_hover.array() < u_max.array()).all())) {
    throw std::invalid_argument(
        "GaussianMlpConfig::ForInputBox: u_hover must be strictly inside [u_min, u_max]");
  }
  GaussianMlpConfig c;
  c.action_center = u_hover;
  c.action_half_range = (u_max - u_hover).cwiseMin(u_hover - u_min);
  return c;
}

void GaussianMlpConfig::Validate() const {
  if (hidden_sizes.empty()) {
    throw std::invalid_argument("GaussianMlpConfig: hidden_sizes must not be empty");
  }
  for (int h : hidden_sizes) {
    if (h < 1) {
      throw std::invalid_argument("GaussianMlpConfig: hidden layer width must be >= 1, got " +
                                  std::to_string(h));
    }
  }
  if (!action_center.allFinite()) {
    throw std::invalid_argument("GaussianMlpConfig: action_center must be finite");
  }
  if (!action_half_range.allFinite() || (action_half_range.array() <= 0.0).any()) {
    throw std::invalid_argument("GaussianMlpConfig: action_half_range must be finite and > 0");
  }
  if (!std::isfinite(log_std_min) || !std::isfinite(log_std_max) || log_std_min > log_std_max) {
    throw std::invalid_argument("GaussianMlpConfig: need finite log_std_min <= log_std_max, got " +
                                std::to_string(log_std_min) + ", " + std::to_string(log_std_max));
  }
  if (!initial_log_std.allFinite() || (initial_log_std.array() < log_std_min).any() ||
      (initial_log_std.array() > log_std_max).any()) {
    throw std::invalid_argument(
        "GaussianMlpConfig: initial_log_std must be within [log_std_min, log_std_max]");
  }
}

GaussianMlpPolicy::GaussianMlpPolicy(const GaussianMlpConfig& config) : config_(config) {
  config_.Validate();
  layer_sizes_.push_back(kStateSize);
  for (int h : config_.hidden_sizes) layer_sizes_.push_back(h);
  layer_sizes_.push_back(kInputSize);
  Eigen::Index offset = 0;
  for (size_t l = 0; l + 1 < layer_sizes_.size(); ++l) {
    Layer layer{layer_sizes_[l], layer_sizes_[l + 1], offset, 0};
    offset += static_cast<Eigen::Index>(layer.out) * layer.in;
    layer.bias_offset = offset;
    offset += layer.out;
    layers_.push_back(layer);
  }
  log_std_offset_ = offset;
  theta_ = Eigen::VectorXd::Zero(offset + kInputSize);

  std::mt19937_64 rng(config_.init_seed);
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    // Glorot uniform: U(−r, r), r = sqrt(6 / (in + out)).
    double r = std::sqrt(6.0 / (layer.in + layer.out));
    if (l + 1 == layers_.size()) r *= 0.01;
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(layer.out) * layer.in; ++i) {
      theta_(layer.weight_offset + i) = Uniform(&rng, -r, r);
    }
  }
  theta_.segment(log_std_offset_, kInputSize) = config_.initial_log_std;
}

void GaussianMlpPolicy::set_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  if (theta.size() != theta_.size()) {
    throw std::invalid_argument("GaussianMlpPolicy::set_parameters: expected " +
                                std::to_string(theta_.size()) + " parameters, got " +
                                std::to_string(theta.size()));
  }
  if (!theta.allFinite()) {
    throw std::invalid_argument("GaussianMlpPolicy::set_parameters: non-finite parameter");
  }
  theta_ = theta;
}

void GaussianMlpPolicy::ClampLogStd() {
  theta_.segment(log_std_offset_, kInputSize) = theta_.segment(log_std_offset_, kInputSize)
                                                    .cwiseMax(config_.log_std_min)
                                                    .cwiseMin(config_.log_std_max);
}

void GaussianMlpPolicy::Forward(const State& error,
                                std::vector<Eigen::VectorXd>* activations) const {
  activations->resize(layers_.size() + 1);
  (*activations)[0] = error;
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const MatMap W(theta_.data() + layer.weight_offset, layer.out, layer.in);
    const auto b = theta_.segment(layer.bias_offset, layer.out);
    Eigen::VectorXd z = W * (*activations)[l] + b;
    // Hidden layers: h_l = tanh(z); the output layer stays linear here (a), see MeanFromOutput.
    if (l + 1 < layers_.size()) z = z.array().tanh();
    (*activations)[l + 1] = std::move(z);
  }
}

Input GaussianMlpPolicy::MeanFromOutput(const Eigen::VectorXd& a) const {
  // μ = center + s ⊙ tanh(a)
  return config_.action_center + config_.action_half_range.cwiseProduct(Input(a.array().tanh()));
}

Input GaussianMlpPolicy::Mean(const State& error) const {
  std::vector<Eigen::VectorXd> act;
  Forward(error, &act);
  return MeanFromOutput(act.back());
}

Input GaussianMlpPolicy::LogStd() const { return theta_.segment(log_std_offset_, kInputSize); }

Input GaussianMlpPolicy::Std() const { return LogStd().array().exp(); }

Input GaussianMlpPolicy::Action(const State& error, const Input& epsilon) const {
  return Mean(error) + Std().cwiseProduct(epsilon);
}

ImitationLoss GaussianMlpPolicy::ImitationLossAndGradient(const State& error, const Input& epsilon,
                                                          const Input& u_teacher,
                                                          Eigen::VectorXd* gradient) const {
  if (!error.allFinite() || !epsilon.allFinite() || !u_teacher.allFinite()) {
    throw std::invalid_argument(
        "GaussianMlpPolicy::ImitationLossAndGradient: non-finite error, epsilon or teacher action");
  }
  std::vector<Eigen::VectorXd> act;
  Forward(error, &act);
  const Eigen::VectorXd& a = act.back();
  const Input tanh_a = a.array().tanh();
  const Input sigma = Std();
  ImitationLoss out;
  out.mean = config_.action_center + config_.action_half_range.cwiseProduct(tanh_a);
  out.action = out.mean + sigma.cwiseProduct(epsilon);
  const Input r = out.action - u_teacher;
  out.loss = r.norm();
  if (gradient == nullptr) return out;

  gradient->setZero(theta_.size());
  if (out.loss == 0.0) return out;
  // ∂L/∂u = (u − u^r) / ‖u − u^r‖
  const Input dL_du = r / out.loss;
  // u = μ + exp(log σ) ⊙ ε  ⇒  ∂L/∂log σ = ∂L/∂u ⊙ σ ⊙ ε
  gradient->segment(log_std_offset_, kInputSize) = dL_du.cwiseProduct(sigma).cwiseProduct(epsilon);
  // μ = c + s ⊙ tanh(a)  ⇒  ∂L/∂a = ∂L/∂u ⊙ s ⊙ (1 − tanh²a)
  Eigen::VectorXd delta =
      dL_du.cwiseProduct(config_.action_half_range)
          .cwiseProduct(Input((1.0 - tanh_a.array().square()).matrix()));
  for (size_t l = layers_.size(); l-- > 0;) {
    const Layer& layer = layers_[l];
    const Eigen::VectorXd& h_in = act[l];
    // z_l = W_l h_{l−1} + b_l:  ∂L/∂W_l = δ_l h_{l−1}ᵀ, ∂L/∂b_l = δ_l
    MutMatMap dW(gradient->data() + layer.weight_offset, layer.out, layer.in);
    dW.noalias() = delta * h_in.transpose();
    gradient->segment(layer.bias_offset, layer.out) = delta;
    if (l == 0) break;
    // δ_{l−1} = (W_lᵀ δ_l) ⊙ (1 − h_{l−1}²), h_{l−1} = tanh(z_{l−1})
    const MatMap W(theta_.data() + layer.weight_offset, layer.out, layer.in);
    Eigen::VectorXd back = W.transpose() * delta;
    delta = back.array() * (1.0 - h_in.array().square());
  }
  return out;
}

}  // namespace skyshield::learning
