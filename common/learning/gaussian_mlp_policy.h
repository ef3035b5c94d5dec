#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "learning/learning_types.h"

// The learning controller's policy (paper §IV-B, DESIGN §5): a Gaussian multilayer perceptron from
// the state error e = x − g to a Normal distribution per input.

namespace skyshield::learning {

struct GaussianMlpConfig {
  /// Widths of the tanh hidden layers (DESIGN §5: two).
  std::vector<int> hidden_sizes = {64, 64};
  /// Mean when the output layer gives 0: the hover input u_hover = [m g, 0, 0] (N, rad, rad);
  /// default a 32 g Crazyflie.
  Input action_center = Input(0.032 * 9.81, 0.0, 0.0);
  /// s in mean = center + s ⊙ tanh(a): the mean stays in center ± s. Use ForInputBox to take the
  /// largest s that keeps the mean inside U.
  Input action_half_range = Input(0.24, 0.35, 0.35);
  /// log σ at initialization, per input.
  Input initial_log_std = Input::Constant(-3.0);
  /// log σ is kept in [log_std_min, log_std_max] after every training step.
  double log_std_min = -7.0;
  double log_std_max = 1.0;
  /// Seed of the weight initialization.
  std::uint64_t init_seed = 1;

  /// The default config with action_center = u_hover and
  /// action_half_range = min(u_max − u_hover, u_hover − u_min) per input, so the mean, symmetric
  /// around hover, is always in U = [u_min, u_max].
  /// @throws std::invalid_argument if u_hover is not strictly inside U or any entry is non-finite.
  static GaussianMlpConfig ForInputBox(const Input& u_hover, const Input& u_min,
                                       const Input& u_max);

  /// @throws std::invalid_argument if hidden_sizes is empty or has a width < 1.
  /// @throws std::invalid_argument if action_center is non-finite or action_half_range is not finite
  ///         and > 0.
  /// @throws std::invalid_argument if log_std_min > log_std_max (or either is non-finite), or
  ///         initial_log_std is outside [log_std_min, log_std_max].
  void Validate() const;
};

/// Result of the imitation loss at one state.
struct ImitationLoss {
  /// L = ‖u^r − u‖₂ (paper §IV-B).
  double loss = 0.0;
  /// u = μ(e) + σ ⊙ ε.
  Input action = Input::Zero();
  Input mean = Input::Zero();
};

/// μ(e) = center + s ⊙ tanh(W_L h_{L−1} + b_L), h_l = tanh(W_l h_{l−1} + b_l), h_0 = e;
/// σ = exp(log σ) a learned, state-independent parameter vector; a sample is u = μ(e) + σ ⊙ ε with
/// ε ~ N(0, I) (reparameterization, Kingma & Welling 2014), so gradients flow through the sample.
///
/// Parameters θ are one flat vector: per layer W_l (out × in, column-major) then b_l, and last log σ.
/// Weights start Glorot-uniform (Glorot & Bengio 2010), the output layer's scaled by 0.01 so the
/// initial mean is ≈ center; biases start at 0.
class GaussianMlpPolicy {
 public:
  /// @throws std::invalid_argument if config.Validate() throws.
  explicit GaussianMlpPolicy(const GaussianMlpConfig& config);

  const GaussianMlpConfig& config() const { return config_; }
  /// [6, hidden..., 3].
  const std::vector<int>& layer_sizes() const { return layer_sizes_; }
  Eigen::Index parameter_count() const { return theta_.size(); }
  const Eigen::VectorXd& parameters() const { return theta_; }
  /// Mutable access for the optimizer; call ClampLogStd() after changing it.
  Eigen::VectorXd* mutable_parameters() { return &theta_; }
  /// @throws std::invalid_argument if theta has the wrong size or a non-finite entry.
  void set_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta);
  /// Projects log σ into [log_std_min, log_std_max].
  void ClampLogStd();

  /// μ(e).
  Input Mean(const State& error) const;
  Input LogStd() const;
  Input Std() const;
  /// u = μ(e) + σ ⊙ ε.
  Input Action(const State& error, const Input& epsilon) const;

  /// L = ‖u^r − u‖₂ at u = μ(e) + σ ⊙ ε and, if gradient != nullptr, ∂L/∂θ (resized). Where L = 0
  /// the gradient is taken as 0 (the norm is not differentiable there).
  /// @throws std::invalid_argument if error, epsilon or u_teacher has a non-finite entry.
  ImitationLoss ImitationLossAndGradient(const State& error, const Input& epsilon,
                                         const Input& u_teacher,
                                         Eigen::VectorXd* gradient) const;

 private:
  struct Layer {
    int in;
    int out;
    Eigen::Index weight_offset;
    Eigen::Index bias_offset;
  };
  // Forward pass keeping every layer's output (activations[0] = e, last = pre-tanh output a).
  void Forward(const State& error, std::vector<Eigen::VectorXd>* activations) const;
  Input MeanFromOutput(const Eigen::VectorXd& a) const;

  GaussianMlpConfig config_;
  std::vector<int> layer_sizes_;
  std::vector<Layer> layers_;
  Eigen::Index log_std_offset_ = 0;
  Eigen::VectorXd theta_;
};

}  // namespace skyshield::learning
