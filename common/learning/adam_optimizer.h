#pragma once

#include <cstdint>

#include <Eigen/Core>

// Adam, Kingma & Ba 2015 ("Adam: A Method for Stochastic Optimization", Algorithm 1), over a flat
// parameter vector. Used to train the learning controller's Gaussian MLP (paper §IV-B).

namespace skyshield::learning {

struct AdamConfig {
  /// Step size α.
  double learning_rate = 1e-3;
  /// Exponential decay rates of the moment estimates.
  double beta1 = 0.9;
  double beta2 = 0.999;
  /// ε added to sqrt(v̂).
  double epsilon = 1e-8;

  /// @throws std::invalid_argument if learning_rate is not finite and > 0.
  /// @throws std::invalid_argument if beta1 or beta2 is not in [0, 1).
  /// @throws std::invalid_argument if epsilon is not finite and > 0.
  void Validate() const;
};

/// For gradient g at step t (t = 1 on the first step):
///
///     m ← β₁ m + (1 − β₁) g,   v ← β₂ v + (1 − β₂) g²
///     m̂ = m / (1 − β₁ᵗ),       v̂ = v / (1 − β₂ᵗ)
///     θ ← θ − α m̂ / (sqrt(v̂) + ε)
class AdamOptimizer {
 public:
  /// @throws std::invalid_argument if n_parameters <= 0 or config.Validate() throws.
  AdamOptimizer(Eigen::Index n_parameters, const AdamConfig& config);

  /// One Adam step on *theta.
  /// @throws std::invalid_argument if theta or gradient has the wrong size.
  /// @throws std::invalid_argument if gradient has a non-finite entry (nothing changes).
  void Step(const Eigen::Ref<const Eigen::VectorXd>& gradient, Eigen::VectorXd* theta);

  /// Replaces the optimizer state (checkpoint restore).
  /// @throws std::invalid_argument if m or v has the wrong size or a non-finite entry, or v < 0.
  void SetState(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& m,
                const Eigen::Ref<const Eigen::VectorXd>& v);

  const AdamConfig& config() const { return config_; }
  std::uint64_t step() const { return step_; }
  const Eigen::VectorXd& first_moment() const { return m_; }
  const Eigen::VectorXd& second_moment() const { return v_; }

 private:
  AdamConfig config_;
  std::uint64_t step_ = 0;
  Eigen::VectorXd m_;
  Eigen::VectorXd v_;
};

}  // namespace skyshield::learning
