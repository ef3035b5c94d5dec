#include "learning/adam_optimizer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::learning {

void AdamConfig::Validate() const {
  if (!std::isfinite(learning_rate) || learning_rate <= 0.0) {
    throw std::invalid_argument("AdamConfig: learning_rate must be finite and > 0, got " +
                                std::to_string(learning_rate));
  }
  if (!(beta1 >= 0.0 && beta1 < 1.0)) {
    throw std::invalid_argument("AdamConfig: beta1 must be in [0, 1), got " + std::to_string(beta1));
  }
  if (!(beta2 >= 0.0 && beta2 < 1.0)) {
    throw std::invalid_argument("AdamConfig: beta2 must be in [0, 1), got " + std::to_string(beta2));
  }
  if (!std::isfinite(epsilon) || epsilon <= 0.0) {
    throw std::invalid_argument("AdamConfig: epsilon must be finite and > 0, got " +
                                std::to_string(epsilon));
  }
}

AdamOptimizer::AdamOptimizer(Eigen::Index n_parameters, const AdamConfig& config)
    : config_(config) {
  if (n_parameters <= 0) {
    throw std::invalid_argument("AdamOptimizer: n_parameters must be > 0, got " +
                                std::to_string(n_parameters));
  }
  config_.Validate();
  m_ = Eigen::VectorXd::Zero(n_parameters);
  v_ = Eigen::VectorXd::Zero(n_parameters);
}

void AdamOptimizer::Step(const Eigen::Ref<const Eigen::VectorXd>& gradient,
                         Eigen::VectorXd* theta) {
  if (gradient.size() != m_.size() || theta->size() != m_.size()) {
    throw std::invalid_argument("AdamOptimizer::Step: expected " + std::to_string(m_.size()) +
                                " parameters, got gradient " + std::to_string(gradient.size()) +
                                " and theta " + std::to_string(theta->size()));
  }
  if (!gradient.allFinite()) {
    throw std::invalid_argument("AdamOptimizer::Step: non-finite gradient");
  }
  ++step_;
  const double t = static_cast<double>(step_);
  const double b1 = config_.beta1;
  const double b2 = config_.beta2;
  // m ← β₁ m + (1 − β₁) g;  v ← β₂ v + (1 − β₂) g²
  m_ = b1 * m_ + (1.0 - b1) * gradient;
  v_ = b2 * v_ + (1.0 - b2) * gradient.cwiseAbs2();
  // θ ← θ − α m̂ / (sqrt(v̂) + ε), m̂ = m / (1 − β₁ᵗ), v̂ = v / (1 − β₂ᵗ)
  const double c1 = 1.0 / (1.0 - std::pow(b1, t));
  const double c2 = 1.0 / (1.0 - std::pow(b2, t));
  theta->array() -= config_.learning_rate * (c1 * m_.array()) /
                    ((c2 * v_.array()).sqrt() + config_.epsilon);
}

void AdamOptimizer::SetState(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& m,
                             const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (m.size() != m_.size() || v.size() != v_.size()) {
    throw std::invalid_argument("AdamOptimizer::SetState: expected moments of size " +
                                std::to_string(m_.size()) + ", got " + std::to_string(m.size()) +
                                " and " + std::to_string(v.size()));
  }
  if (!m.allFinite() || !v.allFinite() || (v.array() < 0.0).any()) {
    throw std::invalid_argument(
        "AdamOptimizer::SetState: moments must be finite and the second moment >= 0");
  }
  step_ = step;
  m_ = m;
  v_ = v;
}

}  // namespace skyshield::learning
